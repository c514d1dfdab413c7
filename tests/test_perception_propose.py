"""Geometric proposals of nacbot-vision: what stands above the floor outside every network instance becomes an
extra instance; the floor, a wall and what the network already covers do not."""
from __future__ import annotations

import numpy as np
import torch

from vlmnode.learn.classes import CATEGORIES, COLOURS, MATERIALS
from vlmnode.learn.group import Instance
from vlmnode.learn.propose import ProposeParams, is_wall, propose
from vlmnode.learn.train_instances import proposals_last

H, W = 40, 60


def _scene() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(depth, height, xy, box mask): a wall 4 m ahead (0-2.5 m high), the floor below it, a 0.5 m box 2 m ahead."""
    depth, height, xy = np.zeros((H, W), np.float32), np.zeros((H, W), np.float32), np.zeros((H, W, 2), np.float32)
    cols = np.linspace(-2.0, 2.0, W)
    wall = np.zeros((H, W), bool)
    wall[:25] = True
    depth[wall] = 4.0
    height[:25] = np.linspace(2.5, 0.0, 25)[:, None]
    xy[:25, :, 0], xy[:25, :, 1] = 4.0, cols[None, :]
    depth[25:] = np.linspace(3.9, 1.0, H - 25)[:, None]  # floor, height 0
    xy[25:, :, 0] = depth[25:]
    xy[25:, :, 1] = cols[None, :] * depth[25:] / 4.0
    box = np.zeros((H, W), bool)
    box[18:30, 25:35] = True
    depth[box] = 2.0
    height[18:30, 25:35] = np.linspace(0.5, 0.05, 12)[:, None]
    xy[box, 0] = 2.0
    xy[18:30, 25:35, 1] = np.linspace(-0.3, 0.3, 10)[None, :]
    return depth, height, xy, box


def _out(thing: np.ndarray | None = None) -> dict[str, torch.Tensor]:
    """Network outputs: background everywhere except `thing` (chair)."""
    cat = torch.zeros(1, len(CATEGORIES), H, W)
    cat[0, 0] = 5.0
    if thing is not None:
        cat[0, CATEGORIES.index("chair")][torch.from_numpy(thing)] = 10.0
    return {"cat": cat, "colour": torch.zeros(1, len(COLOURS), H, W), "material": torch.zeros(1, len(MATERIALS), H, W)}


def test_a_box_the_network_missed_is_proposed_but_not_the_wall_or_floor():
    depth, height, xy, box = _scene()
    props = propose(_out(), [], depth, height, xy)
    assert len(props) == 1
    m = props[0].mask
    assert (m & box).sum() / (m | box).sum() >= 0.8
    assert not (m & (height <= 0.03)).any()  # never the floor
    assert props[0].class_probs[0] == 0.0 and props[0].category != 0


def test_the_wall_is_proposed_when_the_wall_test_is_off_and_nothing_covered_is():
    depth, height, xy, box = _scene()
    loose = ProposeParams(wall_extent=99.0, wall_top=99.0)
    assert len(propose(_out(), [], depth, height, xy, loose)) == 2  # the box and the wall
    net = Instance(box.copy(), CATEGORIES.index("chair"), 0.9, np.eye(len(CATEGORIES))[3], np.ones(len(COLOURS)),
                   np.ones(len(MATERIALS)))
    assert propose(_out(box), [net], depth, height, xy) == []  # the network has the box; the wall is left out


def test_wall_test_needs_a_large_flat_vertical_plane():
    rng = np.random.default_rng(0)
    n = 400
    wall = np.column_stack([np.full(n, 3.0), rng.uniform(-1.5, 1.5, n), rng.uniform(0, 2.5, n)])
    front = np.column_stack([np.full(n, 2.0), rng.uniform(-0.3, 0.3, n), rng.uniform(0, 0.8, n)])  # a cabinet face
    top = np.column_stack([rng.uniform(0, 2, n), rng.uniform(-1, 1, n), np.full(n, 0.75)])  # a table top
    corner = np.concatenate([wall[:200], np.column_stack([rng.uniform(1.0, 3.0, 200), np.full(200, 1.5),
                                                          rng.uniform(0, 1.0, 200)])])  # two faces: not one plane
    p = ProposeParams()
    assert is_wall(wall, p)
    assert not is_wall(front, p) and not is_wall(top, p) and not is_wall(corner, p)


def test_proposal_rows_go_last_in_extraction_order():
    d = {"x": np.arange(6)[:, None].astype(np.float32), "y": np.arange(6), "iou": np.zeros(6, np.float32),
         "frame": np.array([0, 0, 1, 1, 2, 2]), "proposal": np.array([0, 1, 0, 1, 1, 0], bool)}
    r = proposals_last(d)
    assert r["y"].tolist() == [0, 2, 5, 1, 3, 4] and r["proposal"].tolist() == [False] * 3 + [True] * 3
    plain = proposals_last({k: v for k, v in d.items() if k != "proposal"})
    assert plain["y"].tolist() == list(range(6)) and not plain["proposal"].any()

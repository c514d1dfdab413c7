"""Back-projection (thesis eq. 3.5), the TF buffer, and box-centre recovery from visible surfaces."""
from __future__ import annotations

import math

import numpy as np
import pytest

from vlmnode import synthetic as syn
from agent.core.geometry import transform_points
from vlmnode.projection import backproject, box_centre_known_size, mask_cloud, project
from agent.core.geometry import make_transform, matrix_to_quat
from agent.core.tf import TFBuffer


def _camera(pose=(1.0, -2.0, 0.7)):
    k = syn.intrinsics(320, 240, 65.0)
    t_map_cam = syn.planar(*pose) @ syn.base_to_optical(0.03, 0.0, 0.4, 5.0)
    return k, t_map_cam


def test_pixels_with_known_depth_map_to_map_points_within_1cm():
    k, t_map_cam = _camera()
    rng = np.random.default_rng(0)
    # known map points in front of the camera
    pts_cam = np.column_stack([rng.uniform(-1, 1, 50), rng.uniform(-0.5, 0.5, 50), rng.uniform(0.5, 6, 50)])
    pts_map = transform_points(t_map_cam, pts_cam)
    uv, z = project(k, transform_points(np.linalg.inv(t_map_cam), pts_map))
    back = transform_points(t_map_cam, backproject(uv[:, 0], uv[:, 1], z, k))
    assert np.max(np.linalg.norm(back - pts_map, axis=1)) < 0.01


def test_rendered_depth_backprojects_onto_the_box_surface():
    scene = syn.BoxScene([{"id": "box_1", "seg_id": 1, "category": "box", "attributes": ["red"],
                           "position": [3.0, 0.0, 0.5], "size": [1.0, 1.0, 1.0], "yaw": 0.0}])
    k, t_map_cam = _camera((0.0, 0.0, 0.0))
    rgb, depth, seg = scene.render(k, 320, 240, t_map_cam)
    cloud = mask_cloud(seg == 1, depth, k, t_map_cam, max_depth=8.0)
    assert len(cloud.points) > 500
    # the camera looks along +x: visible points lie on the box's near face x = 2.5 (or its top)
    on_face = np.abs(cloud.points[:, 0] - 2.5) < 0.01
    on_top = np.abs(cloud.points[:, 2] - 1.0) < 0.01
    assert np.all(on_face | on_top)
    centre, quality = box_centre_known_size(cloud, [1.0, 1.0, 1.0], 0.0, t_map_cam[:3, 3])
    assert np.linalg.norm(centre - [3.0, 0.0, 0.5]) < 0.01
    # x: only the camera-facing face (one face); y, z: both silhouettes at the full size
    assert np.allclose(quality, [2 / 3, 1.0, 1.0])
    # the raw centroid of visible points is biased toward the camera by about half the depth
    assert np.median(cloud.points[:, 0]) < 2.6


def test_box_centre_of_yawed_box_cut_by_image_border():
    obj = {"id": "sofa_1", "seg_id": 1, "category": "sofa", "position": [2.5, 1.2, 0.4],
           "size": [2.0, 0.9, 0.8], "yaw": 0.5}
    k, t_map_cam = _camera((0.0, 0.0, 0.1))
    _, depth, seg = syn.BoxScene([obj]).render(k, 320, 240, t_map_cam)
    mask = seg == 1
    assert mask[:, -1].any() or mask[:, 0].any() or mask[0].any()  # really cut by the border
    cloud = mask_cloud(mask, depth, k, t_map_cam, 8.0)
    centre, _ = box_centre_known_size(cloud, obj["size"], obj["yaw"], t_map_cam[:3, 3])
    assert np.linalg.norm(centre - obj["position"]) < 0.03


def test_tf_chain_interpolates_at_the_image_stamp():
    buf = TFBuffer(cache=10.0, tolerance=0.05)
    q = matrix_to_quat(np.eye(3))
    buf.add("map", "odom", 0.0, (0.0, 0.0, 0.0), q)  # static (one sample)
    for t, x, yaw in ((1.0, 0.0, 0.0), (2.0, 1.0, math.pi / 2)):
        buf.add("odom", "base_link", t, (x, 0.0, 0.0), (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)))
    buf.add("base_link", "camera_link", 0.0, (0.1, 0.0, 0.4), q)
    t = buf.lookup("map", "camera_link", 1.5)
    yaw = math.pi / 4
    expect = np.array([0.5 + 0.1 * math.cos(yaw), 0.1 * math.sin(yaw), 0.4])
    assert np.allclose(t[:3, 3], expect, atol=1e-6)
    assert abs(math.atan2(t[1, 0], t[0, 0]) - yaw) < 1e-6
    # inverse direction and out-of-range stamps
    assert np.allclose(buf.lookup("camera_link", "map", 1.5), np.linalg.inv(t))
    with pytest.raises(LookupError):
        buf.lookup("map", "camera_link", 5.0)
    with pytest.raises(LookupError, match="not connected"):
        buf.lookup("map", "nowhere", 1.5)


def test_make_transform_roundtrip():
    r = make_transform((1, 2, 3), (0.0, 0.0, math.sin(0.4), math.cos(0.4)))
    assert np.allclose(make_transform(r[:3, 3], matrix_to_quat(r[:3, :3])), r)

"""Spatial relations on hand-placed scenes, and the "what do you see" sentence built from them."""
from __future__ import annotations

import pytest

from vlmnode import relations as rel
from vlmnode.describe import describe, mentioned, plural


def obj(oid, label, pos, size, yaw=0.0, room=None, attrs=()):
    return {"id": oid, "label": label, "position": list(pos), "size": list(size), "yaw": yaw, "room": room,
            "attributes": list(attrs)}


TABLE = obj("table_1", "table", (3.0, 0.0, 0.375), (1.2, 0.8, 0.75), room="kitchen", attrs=["wooden"])
BOX = obj("box_1", "box", (3.1, 0.1, 0.85), (0.2, 0.2, 0.2), yaw=0.3, room="kitchen", attrs=["red"])
CHAIR_L = obj("chair_1", "chair", (2.9, 0.9, 0.45), (0.45, 0.45, 0.9), room="kitchen")
CHAIR_R = obj("chair_2", "chair", (2.9, -0.9, 0.45), (0.45, 0.45, 0.9), room="kitchen")
SOFA = obj("sofa_1", "sofa", (7.0, 3.0, 0.4), (2.0, 0.9, 0.8), yaw=0.5, room="living room")
ROBOT = (0.0, 0.0, 0.0)  # at the origin looking along +x


def test_on_and_under():
    assert rel.on(BOX, TABLE) and not rel.on(TABLE, BOX)
    assert not rel.on(CHAIR_L, TABLE)
    floating = obj("box_2", "box", (3.0, 0.0, 1.3), (0.2, 0.2, 0.2))
    assert not rel.on(floating, TABLE)
    ball = obj("ball_1", "ball", (3.0, 0.0, 0.1), (0.2, 0.2, 0.2))
    assert rel.under(ball, TABLE) and not rel.under(BOX, TABLE)


def test_near_next_to_and_gap_of_yawed_footprints():
    assert rel.gap(CHAIR_L, TABLE) == pytest.approx(0.9 - 0.225 - 0.4, abs=1e-6)
    assert rel.next_to(CHAIR_L, TABLE) and rel.near(CHAIR_L, TABLE)
    assert not rel.next_to(BOX, TABLE)  # it is on the table, not beside it
    assert not rel.near(SOFA, TABLE)
    rotated = obj("shelf_1", "shelf", (3.0, 1.2, 0.8), (1.0, 0.3, 1.6), yaw=1.5708)
    assert rel.gap(rotated, TABLE) == pytest.approx(1.2 - 0.5 - 0.4, abs=1e-3)


def test_left_right_front_behind_as_seen_by_the_robot():
    assert rel.left_of(CHAIR_L, CHAIR_R, ROBOT) and rel.right_of(CHAIR_R, CHAIR_L, ROBOT)
    # turn the robot around (it now stands beyond the table looking back along -x): sides swap
    back = (6.0, 0.0, 3.14159)
    assert rel.right_of(CHAIR_L, CHAIR_R, back) and rel.left_of(CHAIR_R, CHAIR_L, back)
    front = obj("bin_1", "bin", (2.0, 0.0, 0.2), (0.3, 0.3, 0.4))
    assert rel.in_front_of(front, TABLE, ROBOT) and rel.behind(TABLE, front, ROBOT)
    assert rel.behind(front, TABLE, back)
    with pytest.raises(ValueError, match="robot pose"):
        rel.left_of(CHAIR_L, CHAIR_R, None)


def test_in_room_between_and_dispatch():
    assert rel.holds("in", BOX, ["kitchen"]) and not rel.holds("in", SOFA, ["kitchen"])
    assert rel.holds("between", TABLE, [CHAIR_L, CHAIR_R])
    assert not rel.holds("between", SOFA, [CHAIR_L, CHAIR_R])
    assert rel.holds("left_of", CHAIR_L, [TABLE], ROBOT)
    with pytest.raises(ValueError, match="choices: .*between"):
        rel.holds("above", BOX, [TABLE])
    with pytest.raises(ValueError, match="2 anchors"):
        rel.holds("between", BOX, [TABLE])
    with pytest.raises(ValueError, match="position"):
        rel.near({"id": "x"}, TABLE)


def test_all_relations_and_left_to_right_order():
    rels = set(rel.all_relations([TABLE, BOX, CHAIR_L, CHAIR_R], ROBOT))
    assert ("box_1", "on", "table_1") in rels and ("chair_1", "left_of", "chair_2") in rels
    assert ("table_1", "on", "box_1") not in rels
    order = [o["id"] for o in rel.order_left_to_right([CHAIR_R, TABLE, CHAIR_L], ROBOT)]
    assert order == ["chair_1", "table_1", "chair_2"]


def test_describe_sentence_with_counts_attributes_and_relations():
    text = describe([TABLE, BOX, CHAIR_L, CHAIR_R], ROBOT)
    assert text == "I see a wooden table with a red box on it and two chairs beside it."
    assert describe([]) .startswith("I don't see")
    # uncertain objects are never named, only counted
    text = describe([TABLE, dict(SOFA, uncertain=True)], ROBOT, n_uncertain=1)
    assert "sofa" not in text and "cannot identify" in text and "table" in text
    assert mentioned("two chairs and a box", ["chair", "box", "table"]) == ["chair", "box"]
    assert plural("box") == "boxes" and plural("shelf") == "shelves" and plural("chair") == "chairs"

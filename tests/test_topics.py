"""The one topic table (agent.core.topics) against DESIGN §2, and its readers (ROS 2 backend, recorder)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from agent.core import msgs
from agent.core.topics import LATCHED_TOPICS, SENSOR_TOPICS, TOPICS, topic

DESIGN = Path(__file__).resolve().parents[2] / "shared" / "DESIGN.md"


def design_topics() -> dict[str, str]:
    """topic name -> ROS type name (pkg/Type) for every row of DESIGN §2's table."""
    if not DESIGN.exists():
        pytest.skip(f"no {DESIGN} in this checkout")
    text = DESIGN.read_text(encoding="utf-8")
    sec = text[text.index("## 2. Topics"):text.index("## 3.")]
    out: dict[str, str] = {}
    for line in sec.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].startswith("`/"):
            continue
        names = re.findall(r"`(/[^`]+)`", cells[0])
        types = re.findall(r"\b([a-z0-9_]+_msgs/[A-Za-z]+)", cells[1])
        assert names and types, line
        for i, n in enumerate(names):  # "a, b | T1, T2" pairs in order; one type for all otherwise
            out[n] = types[i] if len(types) == len(names) else types[0]
    return out


def test_every_design_topic_is_in_the_table_with_its_type():
    rows = design_topics()
    assert len(rows) >= 19
    for name, ros_type in rows.items():
        row = topic(name)
        pkg, typ = ros_type.split("/")
        assert row.msg.ros_type == f"{pkg}/msg/{typ}", (name, row.msg.ros_type, ros_type)
        assert row.contract, name
    assert {n for n, r in TOPICS.items() if r.contract} == set(rows)


def test_json_topics_name_a_payload_and_others_none():
    for row in TOPICS.values():
        if row.msg is msgs.String:
            assert row.payload is not None, row.name
        else:
            assert row.payload is None, row.name


def test_qos_sets_come_from_the_table():
    assert SENSOR_TOPICS == {"/scan", "/camera/color/image_raw", "/camera/depth/image_raw",
                             "/camera/color/camera_info", "/camera/segmentation/image_raw", "/vlm/annotated"}
    assert {"/map", "/map/rooms", "/vlm/objects", "/sim/objects"} <= LATCHED_TOPICS
    assert "/ten/status" not in LATCHED_TOPICS and "/odom" not in SENSOR_TOPICS


def test_recorder_records_the_table():
    from agent.record.topics import KNOWN_TOPICS
    assert set(KNOWN_TOPICS) == set(TOPICS)
    assert all(KNOWN_TOPICS[n] == (r.msg, r.qos) for n, r in TOPICS.items())


def test_unknown_topic_lists_the_known_ones():
    with pytest.raises(KeyError, match="/ten/status"):
        topic("/ten/statuz")

"""GuiNode: keeps the latest messages and the shared conversation; publishes what the user does."""
from __future__ import annotations

import base64
import io
import json
import math

import numpy as np
import pytest
from PIL import Image as PILImage

from agent.bus import LATCHED_QOS, InProcBus
from agent.msgs import (Bool, OccupancyGrid, Odometry, PoseStamped, Quaternion, String, image_from_array,
                        json_msg)
from agent.node import Node
from nacgui.gui_node import GuiNode, choice_labels, decode_png_b64, is_final


class Recorder(Node):
    """Records what the GuiNode publishes."""

    def __init__(self, bus):
        super().__init__("recorder", bus)
        self.texts: list[str] = []
        self.estops: list[bool] = []
        self.goals: list[PoseStamped] = []
        self.create_subscription(String, "/nac/user_text", lambda m: self.texts.append(m.data))
        self.create_subscription(Bool, "/estop", lambda m: self.estops.append(m.data))
        self.create_subscription(PoseStamped, "/goal_pose", self.goals.append)


@pytest.fixture()
def setup():
    bus = InProcBus(realtime_factor=None)
    node = GuiNode(bus)
    rec = Recorder(bus)
    yield bus, node, rec
    node.destroy()
    rec.destroy()


def reply(bus, **d) -> None:
    bus.publish("/nac/reply", json_msg(d))


def test_turn_collects_ack_progress_result_and_progress_updates_in_place(setup):
    bus, node, rec = setup
    turn = node.send("go to the red box")
    bus.spin_until(lambda: rec.texts, timeout=1.0)
    assert rec.texts == ["go to the red box"]
    reply(bus, text="On my way to the red box.", kind="ack", task_id=7, final=False)
    reply(bus, text="2.0 m to go", kind="progress", task_id=7, final=False)
    reply(bus, text="1.0 m to go", kind="progress", task_id=7, final=False)
    bus.spin_until(lambda: len(turn.replies) == 3, timeout=1.0)
    assert not turn.done
    reply(bus, text="I reached the red box.", kind="result", task_id=7, final=True)
    bus.spin_until(lambda: turn.done, timeout=1.0)
    assert turn.final["text"] == "I reached the red box."
    _, entries, _ = node.conversation()
    assert [(e.role, e.kind) for e in entries] == [("user", "user"), ("assistant", "ack"),
                                                   ("assistant", "progress"), ("assistant", "result")]
    assert entries[2].text == "1.0 m to go"


def test_replies_go_to_the_right_turn_by_task_id(setup):
    bus, node, _ = setup
    t1 = node.send("go to the table")
    reply(bus, text="going", kind="ack", task_id="a", final=False)
    bus.spin_until(lambda: t1.task_id == "a", timeout=1.0)
    t2 = node.send("what do you see")
    reply(bus, text="I see a table.", kind="answer", task_id="b", final=True)
    reply(bus, text="arrived", kind="result", task_id="a", final=True)
    bus.spin_until(lambda: t1.done and t2.done, timeout=1.0)
    assert t1.final["text"] == "arrived"
    assert t2.final["text"] == "I see a table."
    # late news about a finished task is shown but belongs to no new turn
    t3 = node.send("hello")
    reply(bus, text="late progress", kind="progress", task_id="a", final=False)
    bus.spin_until(lambda: node.conversation()[1][-1].text == "late progress", timeout=1.0)
    assert t3.task_id is None and not t3.replies


def test_clarify_choices_open_and_close(setup):
    bus, node, _ = setup
    node.send("go to the box")
    reply(bus, text="Which box?", kind="clarify", choices=["the red box", {"label": "the blue box"}], task_id=1)
    bus.spin_until(lambda: node.choices, timeout=1.0)
    assert node.choices == ["the red box", "the blue box"]
    node.send("the red box")
    assert node.choices == []


def test_bad_reply_and_bad_messages_do_not_crash(setup):
    bus, node, _ = setup
    bus.publish("/nac/reply", String("not json {"))
    bus.publish("/vlm/objects", String('{"not": "a list"}'))
    bus.publish("/ten/status", String("[1, 2"))
    bad = image_from_array(np.zeros((4, 4), np.float32), "32FC1")
    bus.publish("/camera/color/image_raw", bad)
    grid = OccupancyGrid()
    grid.info.width, grid.info.height = 10, 10
    grid.data = np.zeros(7, np.int8)           # wrong size
    bus.publish("/map", grid, LATCHED_QOS)
    bus.spin_until(lambda: node.errors >= 4, timeout=1.0)
    assert node.errors == 4
    assert node.map is None and node.camera is None
    _, entries, _ = node.conversation()
    assert entries[-1].kind == "error" and "not json" in entries[-1].text
    assert not bus.errors


def test_camera_encodings_and_annotated_preferred(setup):
    bus, node, _ = setup
    bgr = np.zeros((4, 6, 3), np.uint8)
    bgr[..., 0] = 200                                  # blue in BGR
    bus.publish("/camera/color/image_raw", image_from_array(bgr, "bgr8"))
    bus.spin_until(lambda: node.camera is not None, timeout=1.0)
    assert node.frame()[0, 0].tolist() == [0, 0, 200]
    ann = np.full((4, 6, 3), 7, np.uint8)
    bus.publish("/vlm/annotated", image_from_array(ann, "rgb8"))
    bus.spin_until(lambda: node.annotated is not None, timeout=1.0)
    assert node.frame_is_annotated() and node.frame()[0, 0].tolist() == [7, 7, 7]


def test_estop_goal_and_odom(setup):
    bus, node, rec = setup
    od = Odometry()
    od.pose.pose.position.x, od.pose.pose.position.y = 1.0, 2.0
    od.pose.pose.orientation = Quaternion.from_yaw(0.5)
    bus.publish("/odom", od)
    node.estop(True)
    node.send_goal(3.0, -1.0, math.pi / 2)
    bus.spin_until(lambda: rec.estops and rec.goals and node.pose, timeout=1.0)
    assert rec.estops == [True] and node.estopped
    g = rec.goals[0]
    assert g.header.frame_id == "map"
    assert (g.pose.position.x, g.pose.position.y) == (3.0, -1.0)
    assert g.pose.orientation.yaw() == pytest.approx(math.pi / 2)
    assert node.pose == pytest.approx([1.0, 2.0, 0.5])
    with pytest.raises(ValueError):
        node.send_goal(float("nan"), 0.0, 0.0)


def test_snapshot_attached_to_final_answer_without_image(setup):
    bus, node, _ = setup
    frame = np.full((8, 8, 3), 99, np.uint8)
    bus.publish("/camera/color/image_raw", image_from_array(frame, "rgb8"))
    bus.spin_until(lambda: node.camera is not None, timeout=1.0)
    node.send("what do you see", snapshot=True)
    reply(bus, text="I see a wall.", kind="answer", task_id=3, final=True)
    bus.spin_until(lambda: node.conversation()[1][-1].role == "assistant", timeout=1.0)
    e = node.conversation()[1][-1]
    assert e.image is not None and e.image[0, 0].tolist() == [99, 99, 99]


def test_png_thumbnail_decoding_and_helpers():
    buf = io.BytesIO()
    PILImage.fromarray(np.full((5, 9, 3), 40, np.uint8)).save(buf, format="PNG")
    b64 = base64.b64encode(buf.getvalue()).decode()
    assert decode_png_b64(b64).shape == (5, 9, 3)
    assert decode_png_b64("data:image/png;base64," + b64)[0, 0].tolist() == [40, 40, 40]
    assert decode_png_b64("bm90IGFuIGltYWdl") is None
    assert is_final({"kind": "ack"}) is False and is_final({"kind": "answer"}) is True
    assert is_final({"kind": "result", "final": False}) is False
    assert choice_labels("nope") == [] and choice_labels(["a", {"id": "b"}, " "]) == ["a", "b"]


def test_conversation_is_capped(setup):
    bus, node, _ = setup
    node.page.max_entries = 5
    for i in range(9):
        node.note(None, f"n{i}")
    _, entries, _ = node.conversation()
    assert [e.text for e in entries] == ["n4", "n5", "n6", "n7", "n8"]

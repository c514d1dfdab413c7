"""GuiNode: keeps the latest messages and the shared conversation; publishes what the user does."""
from __future__ import annotations

import base64
import io
import json
import math

import numpy as np
import pytest
from PIL import Image as PILImage

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.msgs import (Bool, OccupancyGrid, Odometry, PoseStamped, Quaternion, String, image_from_array,
                        json_msg)
from agent.core.node import Node
from nacgui.conversation import choice_labels, is_final, parse_choices
from nacgui.gui_node import GuiNode
from nacgui.images import decode_png_b64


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


def sent(rec: "Recorder", i: int = -1) -> dict:
    """The i-th envelope the GuiNode published on /nac/user_text."""
    return json.loads(rec.texts[i])


def test_turn_collects_ack_progress_result_and_progress_updates_in_place(setup):
    bus, node, rec = setup
    turn = node.send("go to the red box")
    bus.spin_until(lambda: rec.texts, timeout=1.0)
    assert sent(rec) == {"text": "go to the red box", "id": turn.id}
    rid = turn.id
    reply(bus, text="On my way to the red box.", kind="ack", task_id=7, final=False, in_reply_to=rid)
    reply(bus, text="2.0 m to go", kind="progress", task_id=7, final=False, in_reply_to=rid)
    reply(bus, text="1.0 m to go", kind="progress", task_id=7, final=False, in_reply_to=rid)
    bus.spin_until(lambda: len(turn.replies) == 3, timeout=1.0)
    assert not turn.done
    reply(bus, text="I reached the red box.", kind="result", task_id=7, final=True, in_reply_to=rid)
    bus.spin_until(lambda: turn.done, timeout=1.0)
    assert turn.final["text"] == "I reached the red box."
    _, entries, _ = node.conversation()
    assert [(e.role, e.kind) for e in entries] == [("user", "user"), ("assistant", "ack"),
                                                   ("assistant", "progress"), ("assistant", "result")]
    assert entries[2].text == "1.0 m to go" and all(e.turn_id == rid for e in entries)


def test_envelopes_have_unique_ids_mode_and_choice(setup):
    bus, node, rec = setup
    t1 = node.send("hello", session="s1")
    t2 = node.send("what do you see", session="s2", mode="conversation")
    t3 = node.send("the second chair", choice="chair_2")
    bus.spin_until(lambda: len(rec.texts) == 3, timeout=1.0)
    envs = [sent(rec, i) for i in range(3)]
    assert [e["id"] for e in envs] == [t1.id, t2.id, t3.id] and len({t1.id, t2.id, t3.id}) == 3
    assert "mode" not in envs[0] and envs[1]["mode"] == "conversation" and "choice" not in envs[1]
    assert envs[2] == {"text": "the second chair", "id": t3.id, "choice": "chair_2"}
    other = GuiNode(bus)                         # a second page on the same bus never reuses an id
    try:
        assert other.send("hi").id not in {t1.id, t2.id, t3.id}
    finally:
        other.destroy()


def test_replies_go_to_the_turn_named_by_in_reply_to_never_the_oldest(setup):
    bus, node, _ = setup
    t1 = node.send("go to the table", session="ann")
    t2 = node.send("what do you see", session="bob")
    # answered out of order: the second request's answer first
    reply(bus, text="I see a table.", kind="answer", task_id="b", final=True, in_reply_to=t2.id)
    reply(bus, text="going", kind="ack", task_id="a", final=False, in_reply_to=t1.id)
    bus.spin_until(lambda: t2.done and t1.task_id == "a", timeout=1.0)
    assert t2.final["text"] == "I see a table." and not t1.done
    # a reply with no in_reply_to and an unknown task is nobody's (it used to go to the oldest open turn)
    reply(bus, text="someone else's answer", kind="answer", task_id="zz", final=True)
    # a reply naming a request of another client is nobody's here either
    reply(bus, text="for another client", kind="answer", task_id="c", final=True, in_reply_to="other-1")
    # a later result of t1's task without in_reply_to still finds it through the bound task id
    reply(bus, text="arrived", kind="result", task_id="a", final=True)
    bus.spin_until(lambda: t1.done, timeout=1.0)
    assert t1.final["text"] == "arrived" and [r["text"] for r in t1.replies] == ["going", "arrived"]
    assert [r["text"] for r in t2.replies] == ["I see a table."]
    _, entries, _ = node.conversation()      # the shared log shows everything, with whose turn it was
    by_text = {e.text: e for e in entries}
    assert by_text["someone else's answer"].turn_id is None
    assert by_text["for another client"].turn_id == "other-1" and by_text["for another client"].session is None
    assert by_text["I see a table."].session == "bob" and by_text["arrived"].session == "ann"
    # late news about a finished task is shown but belongs to no new turn
    t3 = node.send("hello")
    reply(bus, text="late progress", kind="progress", task_id="a", final=False, in_reply_to=t1.id)
    bus.spin_until(lambda: node.conversation()[1][-1].text == "late progress", timeout=1.0)
    assert t3.task_id is None and not t3.replies and node.open_turns() == 1


def test_two_sessions_interleaved_each_get_their_own_answers(setup):
    """Two sessions send alternately; the robot answers in a scrambled order: no swapped answers."""
    bus, node, rec = setup
    turns = {"ann": [], "bob": []}
    for i in range(10):
        for who in ("ann", "bob"):
            turns[who].append(node.send(f"{who} asks {i}", session=who))
    bus.spin_until(lambda: len(rec.texts) == 20, timeout=1.0)
    envs = [sent(rec, i) for i in range(20)]
    order = envs[1::3] + envs[2::3] + envs[0::3]           # a different order from the asking order
    for e in order:
        reply(bus, text=f"answer to {e['text']}", kind="answer", final=True, task_id=e["id"] + "t",
              in_reply_to=e["id"])
    bus.spin_until(lambda: all(t.done for ts in turns.values() for t in ts), timeout=1.0)
    for who, ts in turns.items():
        assert [t.final["text"] for t in ts] == [f"answer to {who} asks {i}" for i in range(10)]
    assert node.open_turns() == 0


def test_clarify_choices_open_with_ids_and_close(setup):
    bus, node, _ = setup
    t = node.send("go to the box")
    reply(bus, text="Which box?", kind="clarify", task_id=1, in_reply_to=t.id,
          choices=[{"id": "box_1", "text": "the red box"}, {"id": "box_2", "label": "the blue box"}, "the big one"])
    bus.spin_until(lambda: node.choices, timeout=1.0)
    assert node.choices == ["the red box", "the blue box", "the big one"]
    assert node.open_choices() == [("box_1", "the red box"), ("box_2", "the blue box"),
                                   ("the big one", "the big one")]
    node.send("the red box", choice="box_1")
    assert node.choices == [] and node.open_choices() == []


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
    t = node.send("what do you see", snapshot=True)
    reply(bus, text="I see a wall.", kind="answer", task_id=3, final=True, in_reply_to=t.id,
          directive={"intent": "describe"})
    t2 = node.send("what is 2+2", snapshot=True)
    reply(bus, text="4", kind="answer", task_id=4, final=True, in_reply_to=t2.id, directive={"intent": "chat"})
    bus.spin_until(lambda: t.done and t2.done, timeout=1.0)
    entries = node.conversation()[1]
    e = next(x for x in entries if x.text == "I see a wall.")
    assert e.image is not None and e.image[0, 0].tolist() == [99, 99, 99]
    assert next(x for x in entries if x.text == "4").image is None     # only a description gets the frame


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
    assert parse_choices([{"id": "c1", "text": "the chair"}, {"text": "no id"}, {"id": None}]) == \
        [("c1", "the chair"), ("no id", "no id")]


def test_conversation_is_capped(setup):
    bus, node, _ = setup
    node.page.max_entries = 5
    for i in range(9):
        node.note(None, f"n{i}")
    _, entries, _ = node.conversation()
    assert [e.text for e in entries] == ["n4", "n5", "n6", "n7", "n8"]


def test_open_turns_are_bounded_and_awaiting_callers_wake_with_an_error(setup):
    import asyncio
    bus, node, _ = setup
    node.page.max_open_turns = 3
    first = node.send("one")

    async def scenario() -> dict | None:
        waiting = asyncio.ensure_future(node.wait_final_async(first, timeout=60.0))
        await asyncio.sleep(0)                     # the waiter is registered
        for i in range(3):                         # the 4th open request pushes the oldest out
            node.send(f"more {i}")
        return await waiting

    final = asyncio.run(scenario())
    assert final["kind"] == "error" and "gave up" in final["text"] and final["in_reply_to"] == first.id
    assert node.open_turns() == 3 and first.done


def test_page_config_is_validated():
    from nacgui.config import PageConfig
    assert PageConfig.from_extra({"login_max_failures": "3"}).login_max_failures == 3
    for bad in ({"login_max_failures": 0}, {"refresh_s": 0}, {"queue_slots": 100}, {"nope": 1}):
        with pytest.raises(ValueError):
            PageConfig.from_extra(bad)


def test_status_panel_says_when_task_execution_goes_silent(setup):
    """A stale TEN status ('searching') is replaced by 'silent' once no /ten/status came for status_silent_s."""
    from nacgui.views import status_html
    bus, node, _ = setup
    bus.publish("/ten/status", json_msg({"state": "searching", "goal": {"id": "t1"}, "progress": 0.01,
                                         "message": "looking"}))
    bus.spin_until(lambda: node.status is not None, timeout=1.0)
    assert 'data-state="searching"' in status_html(node)
    node.status_wall -= node.page.status_silent_s + 1.0  # as if the last status came that long ago
    html = status_html(node)
    assert 'data-state="silent"' in html and "No word from task execution" in html and "SEARCHING" not in html

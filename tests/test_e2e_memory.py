"""Issue F through the whole system: answers with sources, locate and history from memory."""
from __future__ import annotations


def test_knowledge_locate_and_history_through_the_real_system(make_system):
    system, client, rec = make_system()
    r = client.ask("explain what a lidar is", timeout=120)
    assert r.status == "answered" and "laser" in r.reply.lower(), r.reply
    assert r.reply_msg.get("sources"), "knowledge answers carry their sources"
    assert not rec.moving_cmds(), "a knowledge answer never moves the robot"

    r = client.ask("where is the green box", timeout=60)
    assert r.status == "answered" and "living room" in r.reply.lower(), r.reply

    r = client.ask("turn left", timeout=120)
    assert r.status == "succeeded", r.to_json()
    r = client.ask("what did you do?", timeout=60)
    assert r.status == "answered", r.to_json()
    assert any(w in r.reply.lower() for w in ("turn", "rotat")), r.reply

    r = client.ask("what is the capital of the moon?", timeout=60)
    assert r.status == "answered" and "don't know" in r.reply.lower(), r.reply

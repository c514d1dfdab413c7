"""The in-process bus delivers /estop before work already queued (60 pending chats must not delay a halt)."""
from __future__ import annotations

from agent.core.bus import InProcBus
from agent.core.msgs import Bool, String
from agent.core.node import Node


class Log(Node):
    """Records the order callbacks run in."""

    def __init__(self, bus, name: str = "log", estop_topic: str = "/estop"):
        super().__init__(name, bus)
        self.order: list[str] = []
        self.create_subscription(String, "/nac/user_text", lambda m: self.order.append(f"text:{m.data}"))
        self.create_subscription(Bool, estop_topic, lambda m: self.order.append(f"estop:{m.data}"))


def test_estop_jumps_queued_chat_and_urgent_messages_keep_their_order():
    bus = InProcBus(realtime_factor=None)
    log = Log(bus)
    for i in range(60):
        bus.publish("/nac/user_text", String(f"q{i}"))
    bus.publish("/estop", Bool(True))
    bus.publish("/estop", Bool(False))
    bus.publish("/nac/user_text", String("after"))
    bus.spin_until(lambda: len(log.order) == 63, timeout=1.0)
    assert log.order[:2] == ["estop:True", "estop:False"]                    # first, in their own order
    assert log.order[2:] == [f"text:q{i}" for i in range(60)] + ["text:after"]  # the rest keeps FIFO
    log.destroy()


def test_namespaced_estop_is_urgent_too():
    bus = InProcBus(realtime_factor=None)
    log = Log(bus, estop_topic="/robot2/estop")
    bus.publish("/nac/user_text", String("q"))
    bus.publish("/robot2/estop", Bool(True))
    bus.spin_until(lambda: len(log.order) == 2, timeout=1.0)
    assert log.order == ["estop:True", "text:q"]
    log.destroy()

"""What the LLMNode knows of the world: the object memory, the current view and the robot's pose."""
from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any, Callable

from pydantic import RootModel, ValidationError

from agent.core.bus.ros_convert import request_id, valid_request_id
from agent.core.msgs import Odometry, String
from agent.core.payloads import USER_MODES, Detections, JsonAny, ObjectEntry, Payload, PayloadError, decode_dict

MODES = USER_MODES  # envelope "mode": command (default) may move; conversation answers only


@dataclass
class Request:
    """One message on /nac/user_text, decoded (DESIGN §2): plain text or an envelope.

    ``error`` is set when the message cannot be used (not a string, bad envelope, too long); the
    LLMNode replies with it (to ``id`` when one could be read) instead of parsing anything.
    """
    text: str = ""
    id: str | int | None = None  # the client's request id, echoed as in_reply_to; None for plain text
    mode: str = "command"  # command | conversation
    choice: str | None = None  # id of a clarification choice (a page button), resolved, never parsed
    error: str | None = None


def decode_request(msg: Any, max_chars: int) -> Request:
    """A Request from whatever arrived on /nac/user_text (never raises).

    A String whose data is JSON starting with "{" is an envelope {"text", "id", "mode"?, "choice"?};
    any other string is plain text (so plain ROS clients keep working). A JSON object that is not an
    envelope (no "text" and no "choice") is refused rather than read as words.
    """
    if not isinstance(msg, String):
        kind = "nothing" if msg is None else type(msg).__name__
        rid = request_id(msg) if isinstance(msg, dict) else None
        return Request(id=rid, error=f"I can only read text messages (std_msgs/String), but got {kind}")
    data = msg.data
    if not isinstance(data, str):
        kind = "nothing" if data is None else type(data).__name__
        return Request(id=request_id(data), error=f"the message held {kind}, not text")
    if len(data) > 4 * max_chars + 1000:  # too long even as an envelope: do not parse it
        return Request(id=request_id(data), error=_too_long(len(data), max_chars))
    plain = Request(text=data) if len(data) <= max_chars else Request(error=_too_long(len(data), max_chars))
    if not data.lstrip().startswith("{"):
        return plain
    try:
        env = decode_dict(JsonAny, data)  # a JSON object; the envelope's keys are checked below, worded
    except PayloadError:  # braces in plain text ("{hello}") are just text; so is a bracket bomb,
        return plain      # which the language layer refuses, and JSON that is not an object
    rid = env.get("id")
    if rid is not None and not valid_request_id(rid):
        return Request(error=f"the request id must be a string of at most 200 characters or an integer, "
                             f"not {type(rid).__name__}")
    if "text" not in env and "choice" not in env:
        return Request(id=rid, error='a JSON message must be an envelope {"text": ..., "id": ...}')
    text, mode, choice = env.get("text", ""), env.get("mode"), env.get("choice")
    if text is None and choice is not None:
        text = ""
    if not isinstance(text, str):
        return Request(id=rid, error=f'the envelope\'s "text" must be a string, not {type(text).__name__}')
    if mode in (None, ""):
        mode = "command"
    if mode not in MODES:
        return Request(id=rid, error=f'unknown mode {str(mode)[:40]!r} (use "conversation" or leave it out)')
    if choice is not None:
        if not valid_request_id(choice):
            return Request(id=rid, error="a choice must be the id of one of the choices I offered")
        choice = str(choice)
    if len(text) > max_chars:
        return Request(id=rid, error=_too_long(len(text), max_chars))
    return Request(text=text, id=rid, mode=mode, choice=choice)


def _too_long(n: int, max_chars: int) -> str:
    return f"that message is too long ({n} characters; I read at most {max_chars})"


class _JsonList(RootModel[list[Any]]):
    """Any JSON list: the envelope of a list payload whose entries are checked one by one."""


def decode_entries(data: Any, entry: type[Payload], said: set[str], log: logging.Logger,
                   topic: str) -> list[dict] | None:
    """The entries of a JSON-list message that pass ``entry`` (the contract's model), as sent; None when
    the message is no JSON list. A bad entry is skipped, not the whole message (one odd object must not
    blind the robot), and each reason is logged once (``said`` keeps the reasons already logged)."""
    try:
        items = _JsonList.model_validate_json(data).root if isinstance(data, (str, bytes)) else None
    except (ValidationError, ValueError, RecursionError):
        items = None
    if items is None:
        if "not a list" not in said:
            said.add("not a list")
            log.warning("ignoring malformed %s: not a JSON list", topic)
        return None
    kept = []
    for o in items:
        try:
            entry.decode(o)
        except PayloadError as e:
            if str(e) not in said:
                said.add(str(e))
                log.warning("skipping a malformed %s entry: %s", topic, e)
            continue
        kept.append(o)
    return kept


class WorldView:
    """What the LLMNode knows of the world, from three inputs: the object memory (/vlm/objects, parsed
    only when used), the current view and perception's name (/vlm/detections), the pose (/odom).

    A collaborator with declared state rather than a mixin (issue O): the node and its collaborators read
    ``world.objects``, ``world.pose``, ``world.visible``, ``world.perception``, ``world.det_heard``; each
    JSON input is checked against its contract payload (agent.core.payloads); a bad one is logged and skipped.
    """

    def __init__(self, log: logging.Logger, on_memory: Callable[[list[dict], float], None] | None = None,
                 log_period: float = 1.0):
        self.log = log
        self.on_memory = on_memory  # the knowledge log's hook: (objects, bus time), at most every log_period
        self.log_period = log_period  # s of bus time between knowledge-log passes over the memory
        self.visible: list[dict] = []  # the objects of the latest /vlm/detections
        self.perception = "unknown"  # the perception backend's name, as /vlm/detections says it
        self.pose: tuple[float, float, float] | None = None  # x m, y m, yaw rad in the map frame
        self.det_heard: float | None = None  # s bus time of the last /vlm/detections (perception alive)
        self._objects: list[dict] = []
        self._objects_msg: String | None = None  # newest /vlm/objects not parsed yet
        self._objects_logged = -1e9
        self._said: set[str] = set()  # malformed-input reasons already logged (each once)

    def on_objects(self, msg: String, now: float) -> None:
        """/vlm/objects: kept unparsed until used."""
        # memory arrives with every camera frame; parse it only when it is used (a reply, or the
        # knowledge log at most every `log_period`), not 5 times a second
        self._objects_msg = msg
        if self.on_memory is not None and now - self._objects_logged >= self.log_period:
            self._objects_logged = now
            self.on_memory(self.objects, now)

    @property
    def objects(self) -> list[dict]:
        """The latest /vlm/objects (a message that is no list keeps the previous memory)."""
        msg, self._objects_msg = self._objects_msg, None
        if msg is not None:
            objs = decode_entries(msg.data, ObjectEntry, self._said, self.log, "/vlm/objects")
            if objs is not None:
                self._objects = objs  # the entries that keep the contract, with their extras as sent
        return self._objects

    def on_detections(self, msg: String, now: float) -> None:
        """/vlm/detections: perception is alive; what it verifies in view now."""
        self.det_heard = now
        try:
            d = decode_dict(Detections, msg.data)
        except PayloadError as e:
            self.log.warning("ignoring malformed /vlm/detections: %s", e)
            return
        self.perception = str(d.get("perception", self.perception))
        self.visible = list(d.get("objects", []))

    def on_odom(self, msg: Odometry) -> None:
        """/odom: the robot's pose (x, y, yaw)."""
        p = msg.pose.pose
        self.pose = (p.position.x, p.position.y, p.orientation.yaw())

"""Typed payloads of the JSON carried on std_msgs/String topics (DESIGN §2, §3), with one
encode/decode and validation each (pydantic v2).

Keys are exactly the contract's; every model allows extra keys, since the nodes add documented
extras (docs/ARCHITECTURE.md) and clients must keep working when one is added. ``decode`` checks
a message and returns the model; :func:`decode_dict` returns the message's own dict after the
check (callers that read extras keep their keys and values as sent). A message that fails raises
:class:`PayloadError` naming the topic's payload and the first bad field.
"""
from __future__ import annotations

import json
from typing import Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, RootModel, ValidationError, field_validator, model_validator

# the shared vocabularies of the wire contract (one copy; node packages import them from here)
TEN_STATES = ("idle", "planning", "navigating", "rotating", "moving", "recovering", "searching",
              "succeeded", "failed", "canceled")
ACTIVE_STATES = ("planning", "navigating", "rotating", "moving", "recovering", "searching")
TERMINAL_STATES = ("succeeded", "failed", "canceled")
REPLY_KINDS = ("ack", "progress", "result", "answer", "clarify", "error")
FINAL_KINDS = ("answer", "clarify", "result", "error")  # a reply of these kinds ends a turn
INTENTS = ("navigate", "find", "move", "route", "sequence", "stop", "describe", "locate", "state",
           "chat", "unknown")
MOTION_INTENTS = ("navigate", "find", "move", "route", "sequence")  # intents that move the robot
USER_MODES = ("command", "conversation")  # /nac/user_text "mode"; absent = command

Number = Union[int, float]


class PayloadError(ValueError):
    """A String payload that is not valid JSON or breaks its model; the message says where."""


class Payload(BaseModel):
    """Base of the JSON-object payloads: extra keys allowed and kept."""
    model_config = ConfigDict(extra="allow")

    @classmethod
    def decode(cls, data: str | bytes | dict) -> "Payload":
        """The payload of a message's ``data`` (or an already parsed dict); raises PayloadError."""
        return _validate(cls, data)

    def encode(self) -> str:
        """JSON text for a String message (unset optional keys left out)."""
        return json.dumps(self.model_dump(exclude_unset=True))


class ListPayload(RootModel):
    """Base of the JSON-list payloads."""

    @classmethod
    def decode(cls, data: str | bytes | list) -> "ListPayload":
        return _validate(cls, data)

    def encode(self) -> str:
        return json.dumps(self.model_dump(exclude_unset=True))


def _validate(cls: type, data: Any) -> Any:
    try:
        obj = json.loads(data) if isinstance(data, (str, bytes, bytearray)) else data
    except (ValueError, RecursionError) as e:
        raise PayloadError(f"{cls.__name__}: not JSON ({e})") from None
    try:
        return cls.model_validate(obj)
    except ValidationError as e:
        err = e.errors()[0]
        where = ".".join(str(p) for p in err["loc"]) or "(top)"
        raise PayloadError(f"{cls.__name__}: {where}: {err['msg']}") from None


def decode_dict(model: type, data: str | bytes) -> Any:
    """``data`` parsed and checked against ``model``; returns the parsed JSON itself (dict or list)."""
    try:
        obj = json.loads(data) if isinstance(data, (str, bytes, bytearray)) else data
    except (ValueError, RecursionError) as e:
        raise PayloadError(f"{model.__name__}: not JSON ({e})") from None
    _validate(model, obj)
    return obj


# ------------------------------------------------------------------ /nac/user_text, /nac/reply
class UserText(Payload):
    """/nac/user_text envelope {"text", "id", "mode"?} (+ "choice": a clarification choice's id).
    Plain text (not JSON) is also a valid request: see :func:`user_text`."""
    text: str = ""
    id: str | int | None = None
    mode: Literal["command", "conversation", ""] | None = None
    choice: str | int | None = None

    @field_validator("id", "choice")
    @classmethod
    def _short(cls, v: Any) -> Any:
        if isinstance(v, str) and len(v) > 200:
            raise ValueError("at most 200 characters")
        return v


def user_text(text: str, id: str | None = None, mode: str | None = None, choice: str | None = None) -> str:
    """The JSON text of a request envelope (keys left out when None, as clients send them)."""
    d: dict[str, Any] = {"text": text}
    if id is not None:
        d["id"] = id
    if mode is not None:
        d["mode"] = mode
    if choice is not None:
        d["choice"] = choice
    return _validate(UserText, d).encode()


class Choice(Payload):
    """A clarification choice: its id (what a button sends back) and its words."""
    id: str | int | None = None
    text: str | None = None
    label: str | None = None


class Reply(Payload):
    """/nac/reply {"text", "kind", "choices"?, "image"?, "sources"?, "in_reply_to"?} (+ task_id, final)."""
    text: str
    kind: Literal["ack", "progress", "result", "answer", "clarify", "error"]
    choices: list[Choice | str] | None = None
    image: str | None = None
    sources: list[Any] | None = None
    in_reply_to: str | int | None = None
    task_id: str | int | None = None
    final: bool | None = None

    @property
    def is_final(self) -> bool:
        """Ends its turn: ``final`` when given, else a kind of FINAL_KINDS."""
        return self.final if self.final is not None else self.kind in FINAL_KINDS


# ------------------------------------------------------------------ /llm/directive (DESIGN §3)
class Motion(Payload):
    kind: Literal["rotate", "forward", "backward"]
    direction: Literal["left", "right"] | None = None
    amount: Number | None = None
    unit: str | None = None


class Directive(Payload):
    """A directive: the intent and its fields (DESIGN §3), plus the LLMNode's "id"/"target_id"."""
    intent: Literal["navigate", "find", "move", "route", "sequence", "stop", "describe", "locate", "state",
                    "chat", "unknown"]
    target: dict | None = None
    motion: Motion | None = None
    plan: list[str] | None = None
    steps: list["Directive"] | None = None
    text: str | None = None
    utterance: str | None = None
    id: str | None = None
    target_id: str | None = None


# ------------------------------------------------------------------ /ten/status
class StatusGoal(Payload):
    id: str | None = None
    target_id: str | None = None
    pose: list[Number] | None = Field(default=None, min_length=3, max_length=3)


class Status(Payload):
    """/ten/status {"state", "goal", "progress", "message"} (+ stamp, fault, heartbeat, reason, ...)."""
    state: Literal["idle", "planning", "navigating", "rotating", "moving", "recovering", "searching",
                   "succeeded", "failed", "canceled"]
    goal: StatusGoal | None = None
    progress: Number = Field(default=0.0, ge=0.0, le=1.0)
    message: str = ""
    stamp: Number | None = None
    fault: str | None = None
    heartbeat: bool | None = None

    @property
    def terminal(self) -> bool:
        return self.state in TERMINAL_STATES


# ------------------------------------------------------------------ /vlm/objects, /vlm/detections
class ObjectEntry(Payload):
    """One /vlm/objects entry (+ attributes, size, count, stale, room, localised)."""
    id: str
    label: str
    confidence: Number = Field(ge=0.0, le=1.0)
    position: list[Number] = Field(min_length=3, max_length=3)
    bbox: list[Number] | None = Field(default=None, min_length=4, max_length=4)
    last_seen: Number | None = None


class Objects(ListPayload):
    """/vlm/objects: the object memory, a JSON list of :class:`ObjectEntry`."""
    root: list[ObjectEntry]


class Detection(Payload):
    """One object verified in the current frame."""
    id: str | None = None
    label: str
    confidence: Number | None = None
    position: list[Number] | None = None
    bbox: list[Number] | None = None


class Detections(Payload):
    """/vlm/detections {"stamp", "perception", "objects": [...]}."""
    stamp: Number | None = None
    perception: str | None = None
    objects: list[Detection] = []


class ScanRequest(Payload):
    """/vlm/request_scan {"object_id", "reason"} (+ jump, stamp, localised, next_views): the goal
    object's position jumped, the VLMNode asks the TEN to look around before going on."""
    object_id: str | int


# ------------------------------------------------------------------ /map/rooms, /sim/pose
class Room(Payload):
    name: str
    polygon: list[list[Number]]


class Rooms(ListPayload):
    """/map/rooms: the floor plan, a JSON list of :class:`Room`."""
    root: list[Room]


class SimPose(Payload):
    """/sim/pose {"t", "pose": [x, y, yaw]}: ground truth, bench only."""
    t: Number
    pose: list[Number] = Field(min_length=3, max_length=3)


class JsonAny(Payload):
    """An internal JSON-object topic with no model yet (the table still names it)."""


# ------------------------------------------------------------------ bench-only and internal topics
class Collision(Payload):
    """/sim/collisions {"t", "with", "position": [x, y]} (+ yaw, contact): one contact event, bench only."""
    model_config = ConfigDict(extra="allow", populate_by_name=True)
    t: Number
    with_: str = Field(alias="with")
    position: list[Number] = Field(min_length=2, max_length=3)

    def encode(self) -> str:
        """JSON text with the wire's key "with" (not the attribute's name)."""
        return json.dumps(self.model_dump(exclude_unset=True, by_alias=True))


class SimObjects(Payload):
    """/sim/objects {"scene", "objects": [...]}: simulator ground truth for the oracle perception only
    (a bare JSON list is read as the objects). Entries stay free-form: the oracle skips unusable ones."""
    scene: str | None = None
    objects: list[dict]

    @model_validator(mode="before")
    @classmethod
    def _bare_list(cls, v: Any) -> Any:
        return {"objects": v} if isinstance(v, list) else v


class VlmStatus(Payload):
    """/vlm/status {"perception", "frames", "last_frame_stamp", "age_s", "stale", "camera_info",
    "rejected": {reason: n}, "repaired": {reason: n}}."""
    perception: str | None = None
    frames: int | None = Field(default=None, ge=0)
    last_frame_stamp: Number | None = None
    age_s: Number | None = None
    stale: bool | None = None
    camera_info: bool | None = None
    rejected: dict[str, int] = {}
    repaired: dict[str, int] = {}


# ------------------------------------------------------------------ bus internals (agent.core.bus)
GOAL_STATUSES = ("accepted", "executing", "succeeded", "failed", "canceled", "rejected")  # GoalStatus values


class ActionFeedback(Payload):
    """An action's ``NAME/_action/feedback`` {"goal_id", "feedback": {...}}."""
    goal_id: str
    feedback: dict = {}


class ActionResult(Payload):
    """An action's ``NAME/_action/result`` {"goal_id", "status", "result": {...}}."""
    goal_id: str
    status: Literal["accepted", "executing", "succeeded", "failed", "canceled", "rejected"]
    result: dict = {}


class ServiceRequest(Payload):
    """A ROS 2 backend service call on ``NAME/_request`` {"id", "bus"?, "request"} (request: plain data)."""
    id: str | int
    bus: str | None = None
    request: Any = None


class ServiceResponse(Payload):
    """Its answer on ``NAME/_response`` {"id", "ok", "response"|"error"}; a missing "ok" is a failure."""
    id: str | int
    ok: bool = False
    response: Any = None
    error: str | None = None


def decode_entries(model: type, data: str | bytes | list) -> tuple[list[Any], list[str]]:
    """The entries of a JSON list that pass ``model`` (their own dicts, in order) and one PayloadError
    text per entry that does not: for lists where one bad entry must not cost the good ones (the floor
    plan). Raises PayloadError when ``data`` is not JSON or not a list."""
    try:
        obj = json.loads(data) if isinstance(data, (str, bytes, bytearray)) else data
    except (ValueError, RecursionError) as e:
        raise PayloadError(f"{model.__name__}: not JSON ({e})") from None
    if not isinstance(obj, list):
        raise PayloadError(f"{model.__name__}: (top): a JSON list of entries expected, got {type(obj).__name__}")
    good, bad = [], []
    for i, entry in enumerate(obj):
        try:
            _validate(model, entry)
        except PayloadError as e:
            bad.append(f"entry {i}: {e}")
            continue
        good.append(entry)
    return good, bad

"""GuiNode: the page's only window on the robot; keeps the latest messages and the shared conversation.

The page holds no robot state of its own: every tab reads this node, so all tabs
see the same robot and the same conversation.
"""
from __future__ import annotations

import asyncio
import itertools
import math
import threading
import time
import uuid
from typing import Any

import numpy as np

from agent.core.bus import SENSOR_QOS
from agent.core.msgs import (Bool, Image, OccupancyGrid, Odometry, Path, Point, Pose,
                             PoseStamped, Quaternion, String, stamp)
from agent.core.node import Node
from agent.core.payloads import Detections, Objects, PayloadError, Reply, Status, decode_dict, user_text
from nacgui.config import PageConfig
from nacgui.conversation import Entry, Turn, intent_of, is_final, parse_choices, rid_of
from nacgui.images import to_rgb


class GuiNode(Node):
    """Subscribes to what the page shows, publishes what the user does; thread-safe accessors."""

    def __init__(self, bus: Any, page: PageConfig | None = None, name: str = "nacgui", namespace: str = ""):
        super().__init__(name, bus, namespace)
        self.page = page or PageConfig()
        self.cond = threading.Condition()
        # latest messages (wall time of arrival alongside, for freshness)
        self.camera: tuple[np.ndarray, float] | None = None
        self.annotated: tuple[np.ndarray, float] | None = None
        self.map: OccupancyGrid | None = None
        self.plan: list[tuple[float, float]] = []
        self.pose: list[float] | None = None           # [x, y, yaw] map frame (odom, map->odom identity)
        self.objects: list[dict] = []
        self.detections: dict | None = None
        self.status: dict | None = None
        self.status_wall: float | None = None            # wall time of the last /ten/status
        self.estopped = False
        self.view_version = 0                            # bumps when anything on the map changes
        # shared conversation
        self.entries: list[Entry] = []
        self.version = 0                                 # bumps when the conversation changes
        self.choices: list[str] = []                     # open clarification choices (button labels)
        self.choice_ids: list[str] = []                  # their ids, what a button sends back
        self._turns: dict[str, Turn] = {}                # open turns by request id
        self._by_task: dict[Any, Turn] = {}              # open turns by the LLMNode's task id
        self._prefix = uuid.uuid4().hex[:8]              # request ids unique across pages on one bus
        self._seq = itertools.count(1)
        self.errors = 0                                  # bad messages ignored
        self.text_pub = self.create_topic_publisher("/nac/user_text")
        self.estop_pub = self.create_topic_publisher("/estop")
        self.goal_pub = self.create_topic_publisher("/goal_pose")
        self.create_topic_subscription("/nac/reply", self._on_reply)
        self.create_topic_subscription("/camera/color/image_raw", self._on_camera)
        self.create_topic_subscription("/vlm/annotated", self._on_annotated)
        self.create_topic_subscription("/map", self._on_map)
        self.create_topic_subscription("/plan", self._on_plan)
        self.create_subscription(Odometry, "/odom", self._on_odom, SENSOR_QOS)
        self.create_subscription(String, "/vlm/objects", self._on_objects)
        self.create_topic_subscription("/vlm/detections", self._on_detections)
        self.create_topic_subscription("/ten/status", self._on_status)
        self.create_topic_subscription("/estop", self._on_estop)

    # ------------------------------------------------------------ helpers
    def _bad(self, what: str, err: Exception | str) -> None:
        self.errors += 1
        self.log.warning("ignoring bad %s: %s", what, err)

    def _touch_view(self) -> None:
        self.view_version += 1

    def _add(self, entry: Entry) -> None:
        """Append to the conversation (caller holds the lock)."""
        self.entries.append(entry)
        if len(self.entries) > self.page.max_entries:
            del self.entries[: len(self.entries) - self.page.max_entries]
        self.version += 1
        self.cond.notify_all()

    # ------------------------------------------------------------ callbacks (bus thread)
    def _on_camera(self, msg: Image) -> None:
        try:
            self.camera = (to_rgb(msg), time.time())
        except ValueError as e:
            self._bad("camera image", e)

    def _on_annotated(self, msg: Image) -> None:
        try:
            self.annotated = (to_rgb(msg), time.time())
        except ValueError as e:
            self._bad("annotated image", e)

    def _on_map(self, msg: OccupancyGrid) -> None:
        n = int(msg.info.width) * int(msg.info.height)
        if n <= 0 or np.asarray(msg.data).size != n or msg.info.resolution <= 0:
            self._bad("map", f"{msg.info.width}x{msg.info.height} with {np.asarray(msg.data).size} cells")
            return
        self.map = msg
        self._touch_view()

    def _on_plan(self, msg: Path) -> None:
        self.plan = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]
        self._touch_view()

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose
        pose = [float(p.position.x), float(p.position.y), float(p.orientation.yaw())]
        if all(math.isfinite(v) for v in pose):
            if self.pose is None or max(abs(a - b) for a, b in zip(pose, self.pose)) > 1e-3:
                self._touch_view()
            self.pose = pose

    def _on_objects(self, msg: String) -> None:
        try:
            self.objects = decode_dict(Objects, msg.data)
            self._touch_view()
        except PayloadError as e:
            self._bad("/vlm/objects", e)

    def _on_detections(self, msg: String) -> None:
        try:
            d = decode_dict(Detections, msg.data)
            d["_wall"] = time.time()
            self.detections = d
        except PayloadError as e:
            self._bad("/vlm/detections", e)

    def _on_status(self, msg: String) -> None:
        try:
            self.status = decode_dict(Status, msg.data)
            self.status_wall = time.time()
            self._touch_view()
        except PayloadError as e:
            self._bad("/ten/status", e)

    def _on_estop(self, msg: Bool) -> None:
        self.estopped = bool(msg.data)
        self._touch_view()

    def _on_reply(self, msg: String) -> None:
        try:
            d = decode_dict(Reply, msg.data)
        except PayloadError as e:  # shown as an error line (not counted: the user sees it)
            self.log.warning("bad /nac/reply shown as an error: %s", e)
            d = {"text": str(msg.data), "kind": "error"}
        kind = str(d.get("kind", "answer"))
        tid = d.get("task_id")
        if isinstance(tid, (list, dict)):
            tid = None                                    # unhashable: not a task id we can track
        with self.cond:
            turn = self._assign(d, tid)
            final = is_final(d)
            text = str(d.get("text", ""))
            rid = turn.id if turn is not None else rid_of(d)
            last = self.entries[-1] if self.entries else None
            if kind == "progress" and last is not None and last.kind == "progress" and last.task_id == tid \
                    and last.turn_id == rid:
                last.text, last.wall = text, time.time()        # progress updates in place
                self.version += 1
                self.cond.notify_all()
            else:
                src = d.get("sources") or []
                parsed = parse_choices(d.get("choices"))
                entry = Entry("assistant", text, kind, tid, sources=src if isinstance(src, list) else [src],
                              choices=[label for _, label in parsed], turn_id=rid,
                              session=turn.session if turn is not None else None)
                img = d.get("image")
                if isinstance(img, str) and img:
                    entry.image_b64 = img
                elif final and turn is not None and turn.snapshot is not None and intent_of(d) == "describe":
                    entry.image = turn.snapshot
                if kind == "clarify" and parsed:
                    self.choice_ids = [cid for cid, _ in parsed]
                    self.choices = [label for _, label in parsed]
                elif final:
                    self.choices, self.choice_ids = [], []
                self._add(entry)
            if turn is not None:
                turn.replies.append(d)
                if final:
                    self._close(turn, d)
            self.cond.notify_all()

    def _assign(self, reply: dict, tid: Any) -> Turn | None:
        """The open turn whose request id equals the reply's in_reply_to (None: someone else's reply).

        A reply without in_reply_to belongs to a turn only through a task id that an earlier reply
        with in_reply_to bound to it; never to "the oldest open turn" (that swapped answers).
        """
        now = time.monotonic()
        for t in [t for t in self._turns.values() if now - t.started >= self.page.turn_expiry_s]:
            self._give_up(t, "no reply within the page's turn expiry")
        rid = rid_of(reply)
        if rid is not None:
            turn = self._turns.get(rid)
            if turn is not None and tid is not None and turn.task_id is None:
                turn.task_id = tid
                self._by_task[tid] = turn
            return turn
        if tid is not None:
            return self._by_task.get(tid)
        return None

    # ------------------------------------------------------------ actions (any thread)
    def new_id(self) -> str:
        """A request id unique on the bus (this page's random prefix + a counter)."""
        return f"{self._prefix}-{next(self._seq)}"

    def send(self, text: str, snapshot: bool = True, session: str | None = None, mode: str | None = None,
             choice: str | None = None) -> Turn:
        """Post a user utterance to the shared conversation and publish its envelope on /nac/user_text.

        The envelope is `{"text", "id", "mode"?, "choice"?}` (DESIGN §2): `mode` "conversation" asks the
        LLMNode to answer only; `choice` is the id of a clarification choice (a button), which the LLMNode
        resolves instead of parsing `text`. `snapshot` keeps the camera frame of this moment for a
        "what do you see" answer (a reference, no copy).
        """
        turn = Turn(text=text, id=self.new_id(), session=session)
        if snapshot:
            turn.snapshot = self.frame()
        env = user_text(text, id=turn.id, mode=mode or None, choice=choice)  # checked: raises before posting
        with self.cond:
            self.choices, self.choice_ids = [], []
            self._add(Entry("user", text, turn_id=turn.id, session=session))
            self._turns[turn.id] = turn
            while len(self._turns) > self.page.max_open_turns:      # bounded under a flood: oldest gives up
                self._give_up(next(iter(self._turns.values())), "too many requests were waiting for the robot")
        self.text_pub.publish(String(env))
        return turn

    def _give_up(self, turn: Turn, why: str) -> None:
        """End a turn with the page's own error reply (caller holds the lock); its waiters wake."""
        self._close(turn, {"text": f"Sorry, I gave up waiting for this answer: {why}.", "kind": "error",
                           "in_reply_to": turn.id})
        self.cond.notify_all()

    def _close(self, turn: Turn, final: dict) -> None:
        """Give a turn its final reply, wake its waiters and forget it (caller holds the lock)."""
        turn.final = final
        for fn in turn.waiters:
            fn()
        turn.waiters.clear()
        self._turns.pop(turn.id, None)
        if turn.task_id is not None and self._by_task.get(turn.task_id) is turn:
            del self._by_task[turn.task_id]

    def open_turns(self) -> int:
        """How many turns still wait for their final reply."""
        with self.cond:
            return len(self._turns)

    def note(self, user_text: str | None, reply_text: str, kind: str = "note") -> None:
        """Add a page-made exchange (e.g. a Conversation-mode refusal) without publishing."""
        with self.cond:
            if user_text is not None:
                self._add(Entry("user", user_text))
            self._add(Entry("assistant", reply_text, kind))

    def wait(self, turn: Turn, timeout: float, seen: int = -1) -> bool:
        """Block until the turn ends or the conversation moves past version `seen`; True if it ended."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while not turn.done and self.version <= seen and time.monotonic() < deadline:
                self.cond.wait(min(0.2, max(0.0, deadline - time.monotonic())))
            return turn.done

    def wait_final(self, turn: Turn, timeout: float) -> dict | None:
        """Block until the turn's final reply; None on time-out."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while not turn.done and time.monotonic() < deadline:
                self.cond.wait(min(0.2, max(0.0, deadline - time.monotonic())))
            return turn.final

    async def wait_final_async(self, turn: Turn, timeout: float) -> dict | None:
        """Await the turn's final reply on the caller's event loop (no thread held); None on time-out."""
        loop = asyncio.get_running_loop()
        fut: asyncio.Future = loop.create_future()

        def wake() -> None:                    # bus thread -> event loop
            try:
                loop.call_soon_threadsafe(lambda: fut.done() or fut.set_result(None))
            except RuntimeError:               # the loop is gone (server shut down)
                pass

        with self.cond:
            if turn.done:
                return turn.final
            turn.waiters.append(wake)
        try:
            await asyncio.wait_for(fut, timeout)
        except asyncio.TimeoutError:
            pass
        finally:
            with self.cond:
                if wake in turn.waiters:
                    turn.waiters.remove(wake)
        return turn.final

    def estop(self, on: bool = True) -> None:
        """Publish /estop (true = halt now); safe from any thread."""
        self.estopped = bool(on)
        self.estop_pub.publish(Bool(bool(on)))

    def send_goal(self, x: float, y: float, yaw: float) -> PoseStamped:
        """Publish a map-frame /goal_pose like RViz's 2D Goal Pose."""
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise ValueError(f"goal must be finite, got {(x, y, yaw)}")
        msg = PoseStamped(header=stamp(self.now(), "map"),
                          pose=Pose(position=Point(float(x), float(y), 0.0), orientation=Quaternion.from_yaw(yaw)))
        self.goal_pub.publish(msg)
        return msg

    # ------------------------------------------------------------ readers (any thread)
    def frame(self) -> np.ndarray | None:
        """The camera view: the annotated frame when fresh, else the raw camera frame."""
        ann, cam = self.annotated, self.camera
        if ann is not None and (cam is None or time.time() - ann[1] <= self.page.annotated_fresh_s):
            return ann[0]
        return cam[0] if cam is not None else None

    def frame_is_annotated(self) -> bool:
        ann = self.annotated
        return ann is not None and time.time() - ann[1] <= self.page.annotated_fresh_s

    def fresh_detections(self) -> list[dict]:
        """Objects verified in the current frame, when /vlm/detections is fresh."""
        d = self.detections
        if d is None or time.time() - d.get("_wall", 0.0) > self.page.annotated_fresh_s:
            return []
        objs = d.get("objects")
        return [o for o in objs if isinstance(o, dict)] if isinstance(objs, list) else []

    def conversation(self) -> tuple[int, list[Entry], list[str]]:
        """(version, entries copy, open choices) for rendering."""
        with self.cond:
            return self.version, list(self.entries), list(self.choices)

    def open_choices(self) -> list[tuple[str, str]]:
        """The open clarification choices as (id, label)."""
        with self.cond:
            return list(zip(self.choice_ids, self.choices))

"""Load figures for the page, through a real Gradio server and real HTTP clients.

- `estop_under_load`: how long the page's e-stop takes while N `chat` calls are in flight
  (both ways in: the direct POST the page's button makes, and the queued call gradio_client makes),
  against the same call on an idle page.
- `misrouting`: C page clients x R requests each, all at once; counts answers that were someone
  else's (the robot's reply names the utterance it answered: its directive's `utterance`).
- `two_clients`: two clients asking at the same moment for `rounds` rounds (the swapped-answer case).

The functions here take a page URL; the run on the real system (agent.launcher, in-process bus,
real time) is agent/page_load.py:
    nice .venv/bin/python -m agent.page_load [--chats 60] [--clients 20] [--per-client 5] [--rounds 20]
It prints one JSON object.
"""
from __future__ import annotations

import asyncio
import json
import os
import statistics
import threading
import time
from typing import Any

os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")

# Questions the real robot answers without moving (they exercise the LLMNode, the RAG store and memory).
QUESTIONS = ("what do you see", "where are you", "where is the chair", "what can you do",
             "where is the table", "what are you doing", "where is the sofa", "how do you avoid obstacles")


def _ms(t0: float) -> float:
    return round((time.perf_counter() - t0) * 1000.0, 1)


def _summary(xs: list[float]) -> dict:
    if not xs:
        return {"n": 0}
    return {"n": len(xs), "median_ms": round(statistics.median(xs), 1), "max_ms": round(max(xs), 1),
            "min_ms": round(min(xs), 1)}


async def _sse_result(http: Any, url: str) -> Any:
    """Read a Gradio `/call` event stream until its `complete` (or `error`) event; returns the data."""
    event = None
    async with http.stream("GET", url) as r:
        async for line in r.aiter_lines():
            if line.startswith("event:"):
                event = line.split(":", 1)[1].strip()
            elif line.startswith("data:") and event in ("complete", "error"):
                data = line.split(":", 1)[1].strip()
                if event == "error":
                    raise RuntimeError(f"{url}: {data}")
                return json.loads(data)
    raise RuntimeError(f"{url}: stream ended without a result")


async def _call(http: Any, base: str, api: str, data: list, accepted: Any = None) -> Any:
    """One queued API call (what gradio_client does): POST /call/API, then read its stream.

    `accepted()` is called once the server has taken the call (it is then in flight).
    """
    r = await http.post(f"{base}gradio_api/call/{api}", json={"data": data})
    r.raise_for_status()
    if accepted is not None:
        accepted()
    return await _sse_result(http, f"{base}gradio_api/call/{api}/{r.json()['event_id']}")


async def _estop_direct(http: Any, base: str, on: bool = True, sent: list | None = None, tag: str = "") -> float:
    """The page's e-stop button: a direct (unqueued) POST; returns its latency in ms."""
    t0 = time.perf_counter()
    if sent is not None and on:
        sent.append((tag, t0))
    r = await http.post(f"{base}gradio_api/run/{'estop' if on else 'release_estop'}", json={"data": []})
    r.raise_for_status()
    return _ms(t0)


async def _estop_queued(http: Any, base: str, sent: list | None = None, tag: str = "") -> float:
    t0 = time.perf_counter()
    if sent is not None:
        sent.append((tag, t0))
    await _call(http, base, "estop", [])
    return _ms(t0)


async def _estop_run(base: str, n_chats: int, rounds: int, auth: tuple[str, str] | None,
                     chat_timeout_s: float, sent: list | None) -> dict:
    import httpx
    limits = httpx.Limits(max_connections=n_chats * 2 + 20, max_keepalive_connections=n_chats * 2 + 20)
    async with httpx.AsyncClient(timeout=httpx.Timeout(chat_timeout_s), limits=limits) as http:
        if auth:
            r = await http.post(f"{base}login", data={"username": auth[0], "password": auth[1]})
            r.raise_for_status()
        first_ms = await _estop_direct(http, base, sent=sent, tag="first")   # warm-up, if any: reported apart
        await _estop_direct(http, base, on=False)
        idle_direct, idle_queued = [], []
        for _ in range(rounds):
            idle_direct.append(await _estop_direct(http, base, sent=sent, tag="idle_direct"))
            idle_queued.append(await _estop_queued(http, base, sent=sent, tag="idle_queued"))
            await _estop_direct(http, base, on=False)
        done: list[float] = []
        taken = asyncio.Event()
        n_taken = [0]
        t_start = time.perf_counter()

        def accepted() -> None:
            n_taken[0] += 1
            if n_taken[0] == n_chats:
                taken.set()

        async def chat(i: int) -> str:
            out = await _call(http, base, "chat", [f"{QUESTIONS[i % len(QUESTIONS)]}", "Conversation"], accepted)
            done.append(time.perf_counter())
            return str(out[0] if isinstance(out, list) and out else out)

        tasks = [asyncio.create_task(chat(i)) for i in range(n_chats)]
        await asyncio.wait_for(taken.wait(), chat_timeout_s)     # every chat is in the server now
        load_direct, load_queued, in_flight = [], [], []
        for _ in range(rounds):
            in_flight.append(n_chats - len(done))
            load_direct.append(await _estop_direct(http, base, sent=sent, tag="load_direct"))
            load_queued.append(await _estop_queued(http, base, sent=sent, tag="load_queued"))
            await _estop_direct(http, base, on=False)
        answers = await asyncio.gather(*tasks, return_exceptions=True)
        chat_ms = [round((t - t_start) * 1000.0, 1) for t in done]
    failed = [a for a in answers if isinstance(a, BaseException)]
    return {"chats": n_chats, "rounds": rounds, "first_call_ms": first_ms, "idle_direct": _summary(idle_direct),
            "idle_queued": _summary(idle_queued), "load_direct": _summary(load_direct),
            "load_queued": _summary(load_queued), "load_direct_ms": load_direct, "load_queued_ms": load_queued,
            "chats_in_flight_at_estop": in_flight,
            "chat_done": _summary(chat_ms), "chat_failures": len(failed),
            "chat_failure_examples": [repr(f)[:200] for f in failed[:3]]}


def estop_under_load(url: str, n_chats: int = 60, rounds: int = 5, auth: tuple[str, str] | None = None,
                     chat_timeout_s: float = 300.0, sent: list | None = None) -> dict:
    """E-stop latency (ms) idle and with `n_chats` chat calls in flight (released after each round).

    `sent` (optional) collects (tag, perf_counter) for every e-stop press, in order, to match against
    the moments /estop reaches the bus (see `agent.page_load.run_all`).
    """
    return asyncio.run(_estop_run(url if url.endswith("/") else url + "/", n_chats, rounds, auth,
                                  chat_timeout_s, sent))


class EstopProbe:
    """Records the wall moment (perf_counter) each /estop true reaches (a) the base latch's path (a concurrent
    subscription, as the SimNode's) and (b) an ordinary subscriber such as the TEN (the urgent queue)."""

    def __init__(self, bus: Any):
        from agent.core.msgs import Bool
        from agent.core.node import Node
        self.node = Node("loadtest_estop_probe", bus)
        self.times: list[float] = []
        self.base_times: list[float] = []
        self.node.create_subscription(Bool, "/estop", self._on)
        self.node.create_subscription(Bool, "/estop", self._on_base, concurrent=True)

    def _on(self, msg: Any) -> None:
        if msg.data:
            self.times.append(time.perf_counter())

    def _on_base(self, msg: Any) -> None:
        if msg.data:
            self.base_times.append(time.perf_counter())

    def delivery(self, sent: list, base: bool = False) -> dict:
        """Press -> delivery (ms) per tag, matching presses and deliveries in order."""
        out: dict[str, list[float]] = {}
        for (tag, t0), t1 in zip(sent, self.base_times if base else self.times):
            out.setdefault(tag, []).append(round((t1 - t0) * 1000.0, 1))
        return {tag: _summary(v) | {"ms": v} for tag, v in out.items()}

    def destroy(self) -> None:
        self.node.destroy()


def _client(url: str, auth: tuple[str, str] | None) -> Any:
    from gradio_client import Client
    return Client(url, auth=auth, verbose=False, analytics_enabled=False)


def own_answer(request_text: str, out: Any) -> bool | None:
    """Whether a `chat_json` result answers `request_text` (None: no reply to judge)."""
    if not isinstance(out, dict) or not isinstance(out.get("reply"), dict):
        return None
    reply = out["reply"]
    d = reply.get("directive") if isinstance(reply.get("directive"), dict) else {}
    said = d.get("utterance")
    if said is None:
        return None
    return str(said).strip().lower() == request_text.strip().lower() and reply.get("in_reply_to") == out.get("id")


def _clients_run(url: str, texts: list[list[str]], auth: tuple[str, str] | None, together: bool) -> dict:
    """Each client (own session) asks its texts in order; `together`: a barrier before each round."""
    n = len(texts)
    clients = [_client(url, auth) for _ in range(n)]
    results: list[list[Any]] = [[] for _ in range(n)]
    barrier = threading.Barrier(n)
    errors: list[str] = []

    def work(i: int) -> None:
        for t in texts[i]:
            if together:
                barrier.wait(timeout=600)
            try:
                out = clients[i].predict(t, "Navigation", api_name="/chat_json")
            except Exception as e:  # counted, not raised: a figure, not a test
                errors.append(f"{type(e).__name__}: {e}"[:200])
                out = None
            results[i].append(out)

    t0 = time.perf_counter()
    threads = [threading.Thread(target=work, args=(i,), daemon=True) for i in range(n)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    wall = _ms(t0)
    for c in clients:
        try:
            c.close()
        except Exception:
            pass
    verdicts = [own_answer(t, out) for i in range(n) for t, out in zip(texts[i], results[i])]
    wrong = [(t, (out or {}).get("reply", {}).get("directive", {}).get("utterance"))
             for i in range(n) for t, out in zip(texts[i], results[i]) if own_answer(t, out) is False]
    return {"clients": n, "requests": len(verdicts), "own": verdicts.count(True),
            "misrouted": verdicts.count(False), "unanswered": verdicts.count(None), "errors": errors[:3],
            "misrouted_examples": wrong[:3], "wall_ms": wall}


def misrouting(url: str, clients: int = 20, per_client: int = 5, auth: tuple[str, str] | None = None) -> dict:
    """`clients` page clients x `per_client` requests, all in flight together; counts answers not their own."""
    texts = [[f"{QUESTIONS[(c + k) % len(QUESTIONS)]} (client {c} request {k})" for k in range(per_client)]
             for c in range(clients)]
    return _clients_run(url, texts, auth, together=False)


def two_clients(url: str, rounds: int = 20, auth: tuple[str, str] | None = None) -> dict:
    """Two clients asking different questions at the same moment, `rounds` times."""
    texts = [[f"where are you (round {r})" for r in range(rounds)],
             [f"what do you see (round {r})" for r in range(rounds)]]
    return _clients_run(url, texts, auth, together=True)


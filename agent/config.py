"""Top-level configuration: `NacbotConfig`, one typed dataclass of every package's config, with
`validate()` on every field's value and `set("section.field", value)` reaching nested ones (teb.*).

Sections are the package configs (``sim``, ``ten``, ``vlm``, ``llm``, ``rag``, ``page``, ``record``)
plus ``system`` (what `nacbot run`/`chat` start) and ``gui`` (host, port, login). A value is checked
by its field's type, a range (explicit in RANGES, else: numbers finite and, where the default is
>= 0, not negative), the choices of its registry (CHOICES) and the package's own ``validate()``;
an error names the field, the value and what is allowed.
"""
from __future__ import annotations

import dataclasses
import importlib
import json
import math
import os
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from nacgui.config import GuiConfig  # noqa: F401  (the page's server settings; a section here)


def default_state_dir() -> str:
    """Where `nacbot run` keeps its memory by default: $XDG_STATE_HOME/nacbot, else ~/.local/state/nacbot
    (the XDG base-directory spec's home for state that should survive restarts)."""
    base = os.environ.get("XDG_STATE_HOME", "").strip()
    if not base or not os.path.isabs(base):  # the spec: a relative value is invalid and ignored
        base = str(Path.home() / ".local" / "state")
    return str(Path(base) / "nacbot")


class ConfigError(ValueError):
    """A configuration value that is not allowed; the message names field, value and what is allowed."""


@dataclass
class SystemConfig:
    """What `nacbot run` / `nacbot chat` start; package configs use their defaults plus the overrides."""
    scene: str = "demo"                    # scene name or gen:SEED
    start: tuple[float, float, float] | None = None  # x m, y m, yaw rad; None = scene default
    bus: str = "inproc"                    # inproc | ros2 (agent.core.bus backends)
    namespace: str = ""                    # ROS namespace for several robots
    llm: str = "learned"                   # agent.llm.backends.BACKENDS: learned | rules | openai | llamacpp
    perception: str = "oracle"             # vlmnode.backends.BACKENDS: oracle | learned | models
    realtime_factor: float | None = 1.0    # sim s per wall s; None = as fast as possible
    memory_dir: str | None = None          # persistent object memory, RAG store, task journal; None = temporary
    controller: str | None = None          # TEN local planner override (teb | pure_pursuit)
    ten_overrides: dict = field(default_factory=dict)  # TenConfig field (or teb.field) -> value (ablations)
    vlm_overrides: dict = field(default_factory=dict)  # VlmConfig field -> value (ablations)
    llm_overrides: dict = field(default_factory=dict)  # LlmConfig field -> value (ablations)
    overrides: dict = field(default_factory=dict)      # "section.field[.field]" -> value, any section (--set)


# section -> "module:Class" of its config (imported when first needed: the CLI starts fast)
SECTIONS: dict[str, str] = {
    "system": "agent.config:SystemConfig",
    "gui": "nacgui.config:GuiConfig",
    "sim": "sim.config:SimConfig",
    "ten": "ten.config:TenConfig",
    "vlm": "vlmnode.config:VlmConfig",
    "llm": "agent.llm.config:LlmConfig",
    "rag": "rag.config:RagConfig",
    "page": "nacgui.config:PageConfig",
    "record": "agent.record.config:RecordConfig",
}


def section_class(name: str) -> type:
    """The config class of a section; an unknown section lists the known ones."""
    if name not in SECTIONS:
        raise ConfigError(f"unknown config section {name!r}; known: {', '.join(SECTIONS)}")
    mod, cls = SECTIONS[name].split(":")
    return getattr(importlib.import_module(mod), cls)


def _section_of(cfg: Any) -> str:
    for name, spec in SECTIONS.items():
        if spec.endswith(":" + type(cfg).__name__):
            return name
    return type(cfg).__name__


def _keys(mod: str, attr: str) -> Callable[[], tuple[str, ...]]:
    """Choices read from a registry (a dict or tuple in ``mod``), imported only when checked."""
    def read() -> tuple[str, ...]:
        return tuple(getattr(importlib.import_module(mod), attr))
    return read


def _bus_backends() -> tuple[str, ...]:
    from agent.core.bus import _BACKENDS
    return tuple(sorted(set(_BACKENDS) | {"ros2"}))


# "section.field" -> the registry its value must name (the one list of choices: the registry itself)
CHOICES: dict[str, Callable[[], tuple[str, ...]]] = {
    "system.bus": _bus_backends,
    "system.llm": _keys("agent.llm.backends", "BACKENDS"),
    "system.perception": _keys("vlmnode.backends", "BACKENDS"),
    "system.controller": _keys("ten.controllers", "CONTROLLERS"),
    "llm.backend": _keys("agent.llm.backends", "BACKENDS"),
    "vlm.backend": _keys("vlmnode.backends", "BACKENDS"),
    "vlm.device": lambda: ("auto", "cpu", "cuda"),
    "vlm.sam_model_type": lambda: ("vit_h", "vit_l", "vit_b", "vit_tiny"),
    "ten.controller": _keys("ten.controllers", "CONTROLLERS"),
    "ten.search_guidance": _keys("ten.search", "GUIDANCE"),
    "ten.relevance_backend": _keys("ten.relevance", "RELEVANCE_BACKENDS"),
    "sim.shader": _keys("sim.config", "SHADERS"),
    "rag.embedder": _keys("agent.core.embedder", "EMBEDDERS"),
    "record.compression": lambda: ("zstd", "lz4", "none"),
}

INF = math.inf
# "section.field" -> (low, high): closed interval; fields not listed get the default rule
RANGES: dict[str, tuple[float, float]] = {
    "gui.port": (0, 65535),
    "vlm.threshold": (0.0, 1.0),
    "llm.category_min_sim": (-1.0, 1.0),
    "llm.intent_min_sim": (-1.0, 1.0),
    "llm.learned_ask_confidence": (0.0, 1.0),
    "rag.score_threshold": (-1.0, 1.0),
    "sim.hfov_deg": (1.0, 169.0),
    "sim.odom_noise": (0.0, 1.0),
    # signed quantities (offsets, angles, log-odds): any finite value
    "sim.cam_x": (-INF, INF), "sim.cam_y": (-INF, INF), "sim.cam_pitch_deg": (-90.0, 90.0),
    "vlm.pixel_offset": (-INF, INF),
    "ten.l_occ": (-INF, INF), "ten.l_max": (-INF, INF), "ten.occ_threshold": (-INF, INF),
    "ten.isom_frame_share": (0.0, 1.0),
}
# fields whose value must be > 0 (a rate, a period, a size): a zero would divide or stall
POSITIVE_SUFFIXES = ("_hz", "_rate", "_dt", "resolution", "_period")


def _hints(cls: type) -> dict[str, Any]:
    try:
        return typing.get_type_hints(cls)
    except Exception:  # an annotation that does not resolve: fall back to the defaults' types
        return {}


def _allowed(key: str, default: Any) -> str:
    if key in CHOICES:
        return "one of " + ", ".join(CHOICES[key]())
    if key in RANGES:
        lo, hi = RANGES[key]
        return f"a number in [{lo}, {hi}]"
    if isinstance(default, (int, float)) and not isinstance(default, bool):
        name = key.rsplit(".", 1)[-1]
        if name.endswith(POSITIVE_SUFFIXES) and default > 0:
            return "a finite number > 0"
        return "a finite number >= 0" if default >= 0 else "a finite number"
    return "a value of its type"


def _coerce(key: str, value: Any, hint: Any, default: Any) -> Any:
    """``value`` (a string from the command line, or a Python value) as the field's type."""
    args = typing.get_args(hint)
    optional = type(None) in args
    if optional and (value is None or (isinstance(value, str) and value.lower() in ("none", "null"))):
        return None
    base = next((a for a in args if a is not type(None)), hint) if typing.get_origin(hint) in (
        typing.Union, types.UnionType) else hint
    if base is Any or base is None:
        base = type(default) if default is not None else str
    origin = typing.get_origin(base) or base
    if not isinstance(value, str):
        if origin is float and isinstance(value, int) and not isinstance(value, bool):
            return value  # an int where a float goes: kept as given (same arithmetic as before)
        if isinstance(origin, type) and not isinstance(value, origin):
            raise ConfigError(f"{key}={value!r}: wants {getattr(origin, '__name__', origin)}")
        return value
    try:
        if origin is bool:
            low = value.strip().lower()
            if low in ("1", "true", "yes", "on"):
                return True
            if low in ("0", "false", "no", "off"):
                return False
            raise ValueError("not a boolean")
        if origin is int:
            return int(value)
        if origin is float:
            return float(value)
        if origin is str:
            return value
        if origin in (tuple, list, dict):
            v = json.loads(value) if value.strip()[:1] in "[{" else [s.strip() for s in value.split(",")]
            if origin is tuple:
                v = tuple(v)
            if not isinstance(v, origin):
                raise ValueError(f"not a {origin.__name__}")
            return v
    except (ValueError, TypeError) as e:
        want = {bool: "true or false", int: "an integer", float: "a number"}.get(origin, getattr(origin, "__name__", str(origin)))
        raise ConfigError(f"{key}={value!r}: wants {want} ({e})") from None
    return value


def check_value(key: str, value: Any, default: Any) -> None:
    """Raise ConfigError unless ``value`` is allowed for field ``key`` ("section.field")."""
    if value is None:
        return
    if key in CHOICES:
        choices = CHOICES[key]()
        if value not in choices:
            raise ConfigError(f"{key}={value!r} is not allowed: choose one of {', '.join(choices)}")
        return
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return
    if not math.isfinite(value):
        raise ConfigError(f"{key}={value!r} is not allowed: {_allowed(key, default)}")
    if key in RANGES:
        lo, hi = RANGES[key]
        if not lo <= value <= hi:
            raise ConfigError(f"{key}={value!r} is not allowed: {_allowed(key, default)}")
        return
    if isinstance(default, (int, float)) and not isinstance(default, bool):
        name = key.rsplit(".", 1)[-1]
        if (name.endswith(POSITIVE_SUFFIXES) and default > 0 and value <= 0) or (default >= 0 > value):
            raise ConfigError(f"{key}={value!r} is not allowed: {_allowed(key, default)}")


def set_field(cfg: Any, path: str, value: Any, section: str | None = None) -> Any:
    """Set ``path`` ("field" or "sub.field", e.g. "teb.horizon") of dataclass ``cfg`` to ``value``
    (converted from a string when given one) after checking it; returns ``cfg``."""
    section = section or _section_of(cfg)
    obj, parts = cfg, path.split(".")
    for i, part in enumerate(parts):
        names = {f.name: f for f in dataclasses.fields(obj)}
        key = ".".join([section] + parts[:i + 1])
        if part not in names:
            where = ".".join([section] + parts[:i]) or section
            raise ConfigError(f"{type(obj).__name__} ({where}) has no field {part!r}; known: {', '.join(sorted(names))}")
        if i < len(parts) - 1:
            obj = getattr(obj, part)
            if not dataclasses.is_dataclass(obj):
                raise ConfigError(f"{key} is a value, not a section: set {key}=VALUE")
            continue
        cur = getattr(obj, part)
        if dataclasses.is_dataclass(cur):
            raise ConfigError(f"{key} is a section: set one of its fields, e.g. {key}.{dataclasses.fields(cur)[0].name}=VALUE")
        v = _coerce(key, value, _hints(type(obj)).get(part, type(cur)), cur)
        check_value(key, v, _default(type(obj), part, cur))
        setattr(obj, part, v)
    return cfg


def _default(cls: type, name: str, fallback: Any) -> Any:
    f = {f.name: f for f in dataclasses.fields(cls)}[name]
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    return fallback


def apply_overrides(cfg: Any, overrides: dict, section: str | None = None) -> Any:
    """Set several fields (``{"teb.horizon": "2.5", "max_vel": 0.2}``) and run the config's own
    ``validate()``; the first bad one raises ConfigError. Returns ``cfg``."""
    for key, value in overrides.items():
        set_field(cfg, str(key), value, section)
    if overrides:
        _own_validate(cfg, section or _section_of(cfg))
    return cfg


def _own_validate(cfg: Any, section: str) -> None:
    fn = getattr(cfg, "validate", None)
    if callable(fn):
        try:
            fn()
        except ValueError as e:
            raise ConfigError(f"{section}: {e}") from None


def _walk(cfg: Any, prefix: str) -> typing.Iterator[tuple[str, Any, Any, Any]]:
    """(key, owner, field name, value) of every leaf field, nested dataclasses included."""
    for f in dataclasses.fields(cfg):
        v = getattr(cfg, f.name)
        if dataclasses.is_dataclass(v):
            yield from _walk(v, f"{prefix}.{f.name}")
        else:
            yield f"{prefix}.{f.name}", cfg, f.name, v


def _factory(section: str) -> Callable[[], Any]:
    return lambda: section_class(section)()


@dataclass
class NacbotConfig:
    """Every package's configuration in one tree: ``cfg.ten.teb.horizon``, ``cfg.sim.max_ang_acc``."""
    system: SystemConfig = field(default_factory=SystemConfig)
    gui: GuiConfig = field(default_factory=GuiConfig)
    sim: Any = field(default_factory=_factory("sim"))
    ten: Any = field(default_factory=_factory("ten"))
    vlm: Any = field(default_factory=_factory("vlm"))
    llm: Any = field(default_factory=_factory("llm"))
    rag: Any = field(default_factory=_factory("rag"))
    page: Any = field(default_factory=_factory("page"))
    record: Any = field(default_factory=_factory("record"))

    def set(self, dotted: str, value: Any) -> "NacbotConfig":
        """``set("ten.teb.horizon", "2.5")``: one field of any section, checked."""
        section, _, path = dotted.partition(".")
        if not path:
            raise ConfigError(f"--set wants SECTION.FIELD=VALUE (sections: {', '.join(SECTIONS)}), got {dotted!r}")
        if section not in SECTIONS:
            raise ConfigError(f"unknown config section {section!r} in {dotted!r}; known: {', '.join(SECTIONS)}")
        set_field(getattr(self, section), path, value, section)
        return self

    def validate(self) -> "NacbotConfig":
        """Check every field of every section (type, range, choices), each section's own
        ``validate()``, and that the TEN plans within what the base can do."""
        for section in SECTIONS:
            cfg = getattr(self, section)
            for key, owner, name, value in _walk(cfg, section):
                check_value(key, value, _default(type(owner), name, value))
            _own_validate(cfg, section)
        limits = (("max_vel", "max_lin"), ("max_ang", "max_ang"), ("max_acc", "max_lin_acc"),
                  ("max_ang_acc", "max_ang_acc"))
        for ten_name, sim_name in limits:
            tv, sv = getattr(self.ten, ten_name), getattr(self.sim, sim_name)
            if tv > sv:
                raise ConfigError(f"ten.{ten_name}={tv} exceeds the robot's sim.{sim_name}={sv}: the TEN "
                                  f"must plan within what the base can do (agent.core.robot)")
        return self

    @classmethod
    def from_system(cls, sys_cfg: SystemConfig) -> "NacbotConfig":
        """The tree `nacbot run`/`chat`/the bench build from a SystemConfig and its overrides."""
        cfg = cls(system=sys_cfg)
        set_field(cfg.vlm, "backend", sys_cfg.perception, "vlm")
        set_field(cfg.llm, "backend", sys_cfg.llm, "llm")
        for section, over in (("ten", sys_cfg.ten_overrides), ("vlm", sys_cfg.vlm_overrides),
                              ("llm", sys_cfg.llm_overrides)):
            for k, v in over.items():
                set_field(getattr(cfg, section), str(k), v, section)
        if sys_cfg.controller:  # --controller wins over --ten controller=...
            set_field(cfg.ten, "controller", sys_cfg.controller, "ten")
        for k, v in sys_cfg.overrides.items():
            cfg.set(str(k), v)
        return cfg


def parse_sets(items: list[str]) -> dict[str, str]:
    """``["ten.teb.horizon=2.5", ...]`` -> {"ten.teb.horizon": "2.5"}; a malformed item raises."""
    out: dict[str, str] = {}
    for it in items:
        key, eq, value = it.partition("=")
        if not eq or "." not in key:
            raise ConfigError(f"--set wants SECTION.FIELD=VALUE (sections: {', '.join(SECTIONS)}), got {it!r}")
        out[key.strip()] = value.strip()
    return out

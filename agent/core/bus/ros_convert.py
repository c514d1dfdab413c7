"""Convert ``agent.core.msgs`` dataclasses to and from rclpy messages by field name.

Conversion is generic: our dataclasses use the ROS field names, the rclpy side
says each field's type through ``get_fields_and_field_types()``. Numeric
sequences travel as ``array.array`` on the rclpy side and numpy views on ours
(``Image.data`` uint8, ``LaserScan.ranges`` float32, ``OccupancyGrid.data``
int8), so big arrays are copied once, not element by element. Inbound
messages are checked (``InputLimits``): a non-finite scalar float or an
over-long string raises ``BadMessage`` with the field path, which the bus logs
and drops instead of handing to node code.
"""
from __future__ import annotations

import array
import dataclasses
import importlib
import json
import math
import re
import typing
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

# rclpy field type -> (array.array typecode, numpy dtype) for unbounded/bounded sequences
_SEQ = {"sequence<uint8>": ("B", np.uint8), "sequence<octet>": ("B", np.uint8),
        "sequence<int8>": ("b", np.int8), "sequence<float>": ("f", np.float32),
        "sequence<double>": ("d", np.float64), "sequence<int32>": ("i", np.int32),
        "sequence<uint32>": ("I", np.uint32), "sequence<int16>": ("h", np.int16),
        "sequence<uint16>": ("H", np.uint16)}
_FLOATS = {"float", "double"}
_INTS = {"int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "octet", "byte", "char"}


class BadMessage(ValueError):
    """An inbound ROS message that node code must not see (reason in the text)."""


@dataclass(frozen=True)
class InputLimits:
    """What an inbound message may hold before it is rejected."""
    max_string_len: int = 1_000_000   # characters per string field
    finite_scalars: bool = True       # reject NaN/inf in scalar float fields (arrays may hold inf)


def ros_class(ros_type: str) -> type:
    """Import the rclpy class for ``pkg/msg/Name``; ImportError names the package to install."""
    try:
        pkg, kind, name = ros_type.split("/")
    except ValueError:
        raise ValueError(f"bad ROS type name {ros_type!r}; expected pkg/msg/Name") from None
    try:
        return getattr(importlib.import_module(f"{pkg}.{kind}"), name)
    except (ImportError, AttributeError) as e:
        raise ImportError(f"ROS message type {ros_type} is not available ({e}); "
                          f"install the {pkg} package (ros-{pkg.replace('_', '-')} or your ROS distro's)") from e


def has_ros_class(ros_type: str) -> bool:
    """Whether the rclpy class for ``ros_type`` can be imported here."""
    try:
        ros_class(ros_type)
        return True
    except ImportError:
        return False


@lru_cache(maxsize=None)
def _dc_fields(cls: type) -> dict[str, Any]:
    """Resolved type hints of a message dataclass's fields (ClassVars excluded)."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


@lru_cache(maxsize=None)
def _nested_cls(cls: type, name: str) -> type | None:
    """The dataclass type of a nested field, or of a list's items, or None."""
    hint = _dc_fields(cls)[name]
    if dataclasses.is_dataclass(hint):
        return hint
    args = typing.get_args(hint)
    if typing.get_origin(hint) is list and args and dataclasses.is_dataclass(args[0]):
        return args[0]
    return None


@lru_cache(maxsize=None)
def _ndarray_dtype(cls: type, name: str) -> Any:
    """numpy dtype of an ndarray field's default, or None for non-array fields."""
    if _dc_fields(cls)[name] is not np.ndarray:
        return None
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    return f.default_factory().dtype  # type: ignore[misc]


def _seq_array(value: Any, code: str, dtype: Any) -> array.array:
    out = array.array(code)
    out.frombytes(np.ascontiguousarray(np.asarray(value), dtype=dtype).tobytes())
    return out


def to_ros(obj: Any) -> Any:
    """A new rclpy message holding the values of dataclass ``obj``."""
    msg = ros_class(type(obj).ros_type)()
    _fill_ros(msg, obj)
    return msg


def _fill_ros(msg: Any, obj: Any) -> None:
    ros_fields = msg.get_fields_and_field_types()
    for name in _dc_fields(type(obj)):
        rtype = ros_fields.get(name)
        if rtype is None:
            continue  # a field of ours that this ROS type lacks
        value = getattr(obj, name)
        sub = _nested_cls(type(obj), name)
        if rtype in _SEQ:
            code, dtype = _SEQ[rtype]
            if dtype is np.uint8 and isinstance(value, (bytes, bytearray)):
                setattr(msg, name, bytes(value))
            else:
                setattr(msg, name, _seq_array(value, code, dtype))
        elif sub is not None and isinstance(value, list):
            item_cls = ros_class(sub.ros_type)
            items = []
            for v in value:
                m = item_cls()
                _fill_ros(m, v)
                items.append(m)
            setattr(msg, name, items)
        elif sub is not None:
            _fill_ros(getattr(msg, name), value)
        elif rtype.split("[")[0] in _FLOATS and "[" in rtype:
            setattr(msg, name, np.asarray(value, dtype=np.float64 if rtype.startswith("double") else np.float32))
        elif rtype in _FLOATS:
            setattr(msg, name, float(value))
        elif rtype in _INTS:
            setattr(msg, name, int(value))
        elif rtype == "boolean":
            setattr(msg, name, bool(value))
        elif rtype == "string" or rtype.startswith("string<"):
            setattr(msg, name, str(value))
        elif rtype.startswith("sequence<") and isinstance(value, (list, tuple, np.ndarray)):
            setattr(msg, name, [float(v) if isinstance(v, (float, np.floating)) else v for v in value])
        else:
            setattr(msg, name, value)


def from_ros(msg: Any, cls: type, limits: InputLimits | None = None) -> Any:
    """A dataclass ``cls`` from rclpy ``msg``; with ``limits`` checks it (raises BadMessage)."""
    return _from_ros(msg, cls, limits, cls.__name__)


def _from_ros(msg: Any, cls: type, limits: InputLimits | None, path: str) -> Any:
    kwargs: dict[str, Any] = {}
    for name in _dc_fields(cls):
        if not hasattr(msg, name):
            continue
        value = getattr(msg, name)
        where = f"{path}.{name}"
        sub = _nested_cls(cls, name)
        dtype = _ndarray_dtype(cls, name)
        if dtype is not None:
            if isinstance(value, array.array):
                arr = np.frombuffer(value, dtype=np.dtype(value.typecode)) if len(value) else np.zeros(0, dtype)
            elif isinstance(value, (bytes, bytearray, memoryview)):
                arr = np.frombuffer(value, dtype=np.uint8)
            else:
                arr = np.asarray(value)
            kwargs[name] = arr if arr.dtype == dtype else arr.astype(dtype)
        elif sub is not None and isinstance(value, (list, tuple)):
            kwargs[name] = [_from_ros(v, sub, limits, f"{where}[{i}]") for i, v in enumerate(value)]
        elif sub is not None:
            kwargs[name] = _from_ros(value, sub, limits, where)
        elif isinstance(value, str):
            if limits is not None and len(value) > limits.max_string_len:
                raise BadMessage(f"{where} holds {len(value)} characters (limit {limits.max_string_len})")
            kwargs[name] = value
        elif isinstance(value, float):
            if limits is not None and limits.finite_scalars and not math.isfinite(value):
                raise BadMessage(f"{where} is {value} (must be finite)")
            kwargs[name] = value
        elif isinstance(value, (np.ndarray, array.array, list, tuple)):
            kwargs[name] = [float(v) for v in value]
        else:
            kwargs[name] = value
    return cls(**kwargs)


# ---------------------------------------------------------------- /nac/user_text request envelopes
MAX_REQUEST_ID_LEN = 200  # characters; a longer id is not echoed back (it is not an id a client made)
_ID_RE = re.compile(r'"id"\s*:\s*("(?:[^"\\]|\\.){0,%d}"|-?\d{1,18})' % MAX_REQUEST_ID_LEN)


def valid_request_id(rid: object) -> bool:
    """A request id a reply may echo: a short string or an integer (not a bool, not a float)."""
    if isinstance(rid, bool):
        return False
    return (isinstance(rid, str) and 0 < len(rid) <= MAX_REQUEST_ID_LEN) or isinstance(rid, int)


def request_id(payload: object) -> str | int | None:
    """The ``"id"`` of a /nac/user_text envelope (DESIGN §2), read as far as it can be read.

    ``payload`` is the String's data (or whatever arrived instead: a dict's ``"id"`` is read too).
    Used where a request is refused before it is understood (rate limit, too long, not a string),
    so that the error reply still carries ``in_reply_to``. None when there is no readable id.
    """
    if isinstance(payload, dict):
        rid = payload.get("id")
        return rid if valid_request_id(rid) else None
    if not isinstance(payload, str) or not payload.lstrip().startswith("{"):
        return None
    if len(payload) <= 100_000:
        try:
            d = json.loads(payload)
        except (ValueError, RecursionError):  # broken, or nested deep enough to exhaust the stack
            d = None
        if isinstance(d, dict):
            rid = d.get("id")
            return rid if valid_request_id(rid) else None
    m = _ID_RE.search(payload[:1_000_000])  # too long to parse (or broken JSON): find the field
    if m is None:
        return None
    try:
        rid = json.loads(m.group(1))
    except (ValueError, RecursionError):
        return None
    return rid if valid_request_id(rid) else None

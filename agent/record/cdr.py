"""ROS 2 CDR serialisation of ``agent.core.msgs`` dataclasses without rclpy (via rosbags' typestore).

Used by the MCAP recorder on every backend: each message is converted by field
name to the rosbags class of its ``ros_type`` (Jazzy definitions) and serialised
little-endian CDR, exactly the bytes a ROS 2 publisher sends; ``msgdef`` gives
the concatenated ``ros2msg`` schema text MCAP readers (Foxglove, rosbags, mcap)
need to decode it.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.base import Nodetype

_NP = {"bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
       "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32,
       "int64": np.int64, "uint64": np.uint64, "float32": np.float32, "float64": np.float64}


@lru_cache(maxsize=1)
def typestore() -> Any:
    """The ROS 2 Jazzy type store (standard message definitions, no ROS install needed)."""
    return get_typestore(Stores.ROS2_JAZZY)


def msgdef(ros_type: str) -> str:
    """The ros2msg schema text (with dependencies) for ``pkg/msg/Name``."""
    if ros_type not in typestore().types:
        raise KeyError(f"no ROS 2 definition for {ros_type!r} in the Jazzy type store")
    return typestore().generate_msgdef(ros_type, ros_version=2)[0]


def _convert(value: Any, ros_type: str) -> Any:
    ts = typestore()
    cls = ts.types[ros_type]
    kwargs = {}
    for name, (ntype, spec) in ts.fielddefs[ros_type][1]:
        v = getattr(value, name)
        if ntype == Nodetype.BASE:
            base = spec[0]
            kwargs[name] = str(v) if base == "string" else (bool(v) if base == "bool" else
                                                             (float(v) if base.startswith("float") else int(v)))
        elif ntype == Nodetype.NAME:
            kwargs[name] = _convert(v, spec)
        else:  # ARRAY or SEQUENCE of (ntype, spec)
            (etype, espec), _ = spec
            if etype == Nodetype.BASE and espec[0] in _NP:
                if isinstance(v, (bytes, bytearray, memoryview)):
                    arr = np.frombuffer(v, np.uint8)
                else:
                    arr = np.asarray(v)
                kwargs[name] = np.ascontiguousarray(arr, dtype=_NP[espec[0]]).reshape(-1)
            elif etype == Nodetype.BASE:
                kwargs[name] = [str(x) for x in v]
            else:
                kwargs[name] = [_convert(x, espec) for x in v]
    return cls(**kwargs)


def serialize(msg: Any) -> bytes:
    """CDR bytes (with the 4-byte encapsulation header) of dataclass ``msg``."""
    return bytes(typestore().serialize_cdr(_convert(msg, msg.ros_type), msg.ros_type))


def deserialize(data: bytes, ros_type: str) -> Any:
    """The rosbags message object for CDR ``data`` (tests, tools)."""
    return typestore().deserialize_cdr(data, ros_type)

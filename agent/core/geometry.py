"""Planar and 3-D frame helpers shared by every package (issue O): angle wrapping, planar
poses as 4x4 transforms, map <-> local points, quaternion <-> rotation matrix.

The float operations are exactly those of the copies they replace (sim, vlmnode, ten), in the
same order: the bench's episodes are chaotic and a 1e-16 change in a transform changes them.
Quaternions are ROS order (x, y, z, w) unless a name says ``wxyz`` (SAPIEN's order).
"""
from __future__ import annotations

import math

import numpy as np


def wrap(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def point_in_polygon(x: float, y: float, poly) -> bool:
    """Even-odd rule: whether (x, y) lies inside the polygon [[x, y], ...] (the floor plan's rooms)."""
    inside = False
    n = len(poly)
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        if (y0 > y) != (y1 > y):
            xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if x < xi:
                inside = not inside
    return inside


def angle_diff(a: float, b: float) -> float:
    """|a - b| on the circle, in [0, pi]."""
    return abs(wrap(a - b))


def planar(x: float, y: float, yaw: float) -> np.ndarray:
    """4x4 transform of a planar pose (x m, y m, yaw rad about +z)."""
    t = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    t[:2, :2] = [[c, -s], [s, c]]
    t[0, 3], t[1, 3] = x, y
    return t


def rot_z(yaw: float) -> np.ndarray:
    """3x3 rotation about +z (a body's frame -> the map frame)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def to_local(px: float, py: float, x: float, y: float, yaw: float) -> tuple[float, float]:
    """Map point (px, py) in the frame of a pose (x, y, yaw): (ahead, left) in metres."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = px - x, py - y
    return c * dx + s * dy, -s * dx + c * dy


def to_map(lx: float, ly: float, x: float, y: float, yaw: float) -> tuple[float, float]:
    """Inverse of :func:`to_local`: a point given in the pose's frame, in the map frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * lx - s * ly, y + s * lx + c * ly


def yaw_to_quat(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw`` about +z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def yaw_to_quat_wxyz(yaw: float) -> list[float]:
    """[w, x, y, z] of a rotation by ``yaw`` about +z (SAPIEN's order)."""
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def quat_to_yaw(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rad) of a quaternion; roll and pitch are ignored."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quat_to_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """3x3 rotation matrix of a quaternion (normalised first)."""
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(r: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a proper rotation matrix (component magnitudes from the diagonal, signs
    from the off-diagonal; w >= 0). This is the SimNode's published /tf, so it must stay as is."""
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2.0, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2.0, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2.0, r[1, 0] - r[0, 1])
    return (float(x), float(y), float(z), float(w))


def translation_quaternion(t: np.ndarray) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
    """((x, y, z), (qx, qy, qz, qw)) of a 4x4 transform (rotation must be proper)."""
    return tuple(float(v) for v in t[:3, 3]), matrix_to_quat(t[:3, :3])


def make_transform(translation, quat) -> np.ndarray:
    """4x4 homogeneous transform from a translation (x, y, z) and a quaternion (x, y, z, w)."""
    t = np.eye(4)
    t[:3, :3] = quat_to_matrix(*quat)
    t[:3, 3] = translation
    return t


def transform_points(t: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Apply a 4x4 transform to an (N, 3) array of points."""
    return pts @ t[:3, :3].T + t[:3, 3]

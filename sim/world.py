"""The SAPIEN world: static scene, a kinematic diff-drive TurtleBot3 base, RGB-D camera and lidar.

Motion is exact diff-drive kinematics with acceleration limits; every step's swept
footprint is checked against the 2-D ground truth and stopped at contact, which is
recorded as a collision event. The lidar is cast against the same 2-D geometry; the
camera is rendered by SAPIEN (CPU via lavapipe is fine at 320x240).
"""
from __future__ import annotations

import logging
import math
import os
from dataclasses import dataclass

import numpy as np

# lavapipe renders with one worker thread unless told otherwise: the node thread busy-waits on the
# frame, so more workers only fight it for the cores (measured in a full system on 2 cores: camera
# frame 40 ms -> 27 ms, episode 1.9x -> 2.9x real time). Must be set before the Vulkan device exists.
os.environ.setdefault("LP_NUM_THREADS", "1")
import sapien  # noqa: E402

from sim.camera import in_view_wedge, read_frame
from sim.colors import STRUCTURE
from sim.config import SHADERS, SimConfig
from agent.core.geometry import planar, wrap, yaw_to_quat_wxyz
from sim.geometry2d import Obstacles
from sim.scene import Scene, load_scene
from sim.scene_parse import DOOR_HEIGHT
from sim.shader_pack import shader_dir
from sim.shapes import parts_for

COLOR_FORMAT = "r8g8b8a8unorm"  # the camera's Color picture (SAPIEN's default is r32g32b32a32sfloat)
log = logging.getLogger("nacbot.sim")
_Q_X_TO_Z = [0.7071068, 0.0, -0.7071068, 0.0]  # wxyz, rotates a +x axis onto +z


@dataclass
class CollisionEvent:
    """The base was stopped by something other than the floor."""
    t: float  # s, world time
    with_: str  # wall or object id
    position: tuple[float, float]  # m, robot centre at contact
    yaw: float  # rad
    contact: tuple[float, float]  # m, nearest point of the obstacle

    def to_json(self) -> dict:
        return {"t": round(self.t, 4), "with": self.with_,
                "position": [round(self.position[0], 4), round(self.position[1], 4)],
                "yaw": round(self.yaw, 4), "contact": [round(self.contact[0], 4), round(self.contact[1], 4)]}


def _mat_to_pose(T: np.ndarray) -> sapien.Pose:
    return sapien.Pose(T)


_FRACTIONS: dict[int, np.ndarray] = {}  # n -> the n sub-step fractions of a physics step's sweep (read-only)


class World:
    """One simulated world; build once per process where possible (the first render compiles shaders)."""

    def __init__(self, scene: Scene | str, cfg: SimConfig | None = None, start=None):
        self.cfg = (cfg or SimConfig()).validate()
        self.scene = load_scene(scene) if isinstance(scene, str) else scene
        self.obstacles: Obstacles = self.scene.obstacles()
        self.t = 0.0  # s, world time
        self.collisions: list[CollisionEvent] = []
        self._rng = np.random.default_rng(self.cfg.seed)
        self._cmd = (0.0, 0.0)  # commanded (v m/s, w rad/s)
        self.velocity = (0.0, 0.0)  # actual (v, w) after acceleration limits
        self._touching: set[str] = set()
        self._closed = False
        sx, sy, syaw = self.scene.start if start is None else start
        self._check_free(float(sx), float(sy), "start")
        self._pose = (float(sx), float(sy), wrap(float(syaw)))
        self._odom = self._pose  # odom frame == map frame at start (map->odom identity without noise)
        self.K, self.T_base_camera = self._camera_model()
        self._sp = None
        self._cull_state: np.ndarray | None = None
        self._frame_cache: tuple[tuple[float, float, float], tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None
        try:
            self._build_sapien()
        except Exception:
            self.close()
            raise

    # ---------------------------------------------------------------- construction
    def _camera_model(self) -> tuple[np.ndarray, np.ndarray]:
        c = self.cfg
        fx = (c.width / 2.0) / math.tan(math.radians(c.hfov_deg) / 2.0)
        # ROS convention: pixel (u, v) integer indices are pixel centres
        K = np.array([[fx, 0.0, c.width / 2.0 - 0.5], [0.0, fx, c.height / 2.0 - 0.5], [0.0, 0.0, 1.0]])
        p = math.radians(c.cam_pitch_deg)
        fwd = np.array([math.cos(p), 0.0, -math.sin(p)])
        up = np.array([math.sin(p), 0.0, math.cos(p)])
        T = np.eye(4)
        T[:3, 0] = [0.0, -1.0, 0.0]  # optical x = right
        T[:3, 1] = -up  # optical y = down
        T[:3, 2] = fwd  # optical z = forward
        T[:3, 3] = [c.cam_x, c.cam_y, c.cam_z]
        return K, T

    def _build_sapien(self) -> None:
        c = self.cfg
        sp = sapien.Scene()
        self._sp = sp
        sp.set_timestep(c.physics_dt)
        x0, y0, x1, y1 = self.scene.bounds(margin=1.0)
        floor_mat = sapien.render.RenderMaterial(base_color=[*STRUCTURE["floor"], 1.0])
        ground = sp.add_ground(0.0, render_material=floor_mat,
                               render_half_size=[max(x1 - x0, y1 - y0) + 5.0] * 2)
        ground.set_pose(sapien.Pose([(x0 + x1) / 2, (y0 + y1) / 2, 0.0]))
        sp.set_ambient_light([0.45, 0.45, 0.45])
        sp.add_directional_light([0.3, 0.2, -1.0], [0.55, 0.55, 0.55], shadow=False)
        sp.add_directional_light([-0.4, -0.6, -0.5], [0.25, 0.25, 0.25], shadow=False)
        self._entity_to_seg: dict[int, int] = {}
        self._cull_items: list[tuple] = []  # (render body, x, y, reach) of each object
        wall_col = [*STRUCTURE["wall"], 1.0]
        for w in self.scene.walls:
            b = sp.create_actor_builder()
            half = [w.length / 2 + w.thickness / 2, w.thickness / 2, w.height / 2]
            b.add_box_visual(half_size=half, material=wall_col)
            e = b.build_static(name=f"structure:{w.id}")
            e.set_pose(sapien.Pose([(w.a[0] + w.b[0]) / 2, (w.a[1] + w.b[1]) / 2, w.height / 2], yaw_to_quat_wxyz(w.yaw)))
        wall_h = max((w.height for w in self.scene.walls), default=2.5)
        for o in self.scene.objects:
            b = sp.create_actor_builder()
            for part in parts_for(o.category, o.size, o.color):
                b.add_box_visual(sapien.Pose(list(part.center)), half_size=list(part.half),
                                 material=[*part.color, 1.0])
            e = b.build_static(name=o.id)
            e.set_pose(sapien.Pose([o.position[0], o.position[1], o.z_min], yaw_to_quat_wxyz(o.yaw)))
            self._entity_to_seg[e.per_scene_id] = o.seg_id
            self._cull_items.append((e.find_component_by_type(sapien.render.RenderBodyComponent),
                                     o.position[0], o.position[1], math.hypot(o.size[0], o.size[1]) / 2))
            if o.kind == "door" and wall_h > DOOR_HEIGHT:  # wall header above the door frame
                hb = sp.create_actor_builder()
                hb.add_box_visual(half_size=[o.size[0] / 2, o.size[1] / 2 - 0.01, (wall_h - DOOR_HEIGHT) / 2],
                                  material=wall_col)
                he = hb.build_static(name=f"structure:{o.id}_header")
                he.set_pose(sapien.Pose([o.position[0], o.position[1], (wall_h + DOOR_HEIGHT) / 2], yaw_to_quat_wxyz(o.yaw)))
        rb = sp.create_actor_builder()
        rb.add_cylinder_collision(sapien.Pose([0, 0, c.robot_height / 2], _Q_X_TO_Z), radius=c.radius,
                                  half_length=c.robot_height / 2)
        rb.add_cylinder_visual(sapien.Pose([0, 0, c.robot_height / 2], _Q_X_TO_Z), radius=c.radius,
                               half_length=c.robot_height / 2, material=[*STRUCTURE["robot"], 1.0])
        rb.add_box_visual(sapien.Pose([-0.05, 0, (c.robot_height + c.cam_z) / 2]),
                          half_size=[0.02, 0.02, (c.cam_z - c.robot_height) / 2], material=[0.3, 0.3, 0.3, 1.0])
        self._robot = rb.build_kinematic(name="robot")
        self._robot.set_pose(self._sapien_base_pose(self._pose))
        fovy = 2.0 * math.atan((c.height / 2.0) / self.K[0, 0])
        if c.shader not in SHADERS:
            raise ValueError(f"SimConfig.shader {c.shader!r} unknown; choices: {', '.join(SHADERS)}")
        sapien.render.set_camera_shader_dir(shader_dir(c.shader))  # global in SAPIEN: taken by the camera made next
        # 8-bit colour target: the GPU rounds instead of our converter reading 4 floats a pixel (2.5 ms of a
        # lavapipe frame); same pictures but for 1 level in ~3e-6 of the pixels. Global too.
        sapien.render.set_picture_format("Color", COLOR_FORMAT)
        self._cam = sp.add_camera("rgbd", c.width, c.height, fovy, c.near, c.far)
        self._shader = c.shader
        self._seg_lut = np.zeros(max([0, *self._entity_to_seg]) + 1, np.int32)
        for ent, seg in self._entity_to_seg.items():
            self._seg_lut[ent] = seg
        self._place_camera(self._pose)

    @staticmethod
    def _sapien_base_pose(pose: tuple[float, float, float]) -> sapien.Pose:
        return sapien.Pose([pose[0], pose[1], 0.0], yaw_to_quat_wxyz(pose[2]))

    def _place_camera(self, pose: tuple[float, float, float]) -> None:
        # SAPIEN cameras look along +x with +z up; optical = (x right, y down, z forward)
        T_opt = planar(*pose) @ self.T_base_camera
        T_sap = np.eye(4)
        T_sap[:3, 0] = T_opt[:3, 2]
        T_sap[:3, 1] = -T_opt[:3, 0]
        T_sap[:3, 2] = -T_opt[:3, 1]
        T_sap[:3, 3] = T_opt[:3, 3]
        self._cam.set_entity_pose(_mat_to_pose(T_sap))

    # ---------------------------------------------------------------- state
    @property
    def pose(self) -> tuple[float, float, float]:
        """Ground-truth (x, y, yaw) of base_link in the map frame."""
        return self._pose

    @property
    def odom_pose(self) -> tuple[float, float, float]:
        """Integrated odometry (x, y, yaw) of base_link in the odom frame (noisy if configured).

        The odom frame coincides with the map frame at start / after ``set_pose``.
        """
        return self._odom

    def map_to_odom(self) -> np.ndarray:
        """4x4 map->odom correction such that map->odom->base_link equals the true pose."""
        return planar(*self._pose) @ np.linalg.inv(planar(*self._odom))

    def set_cmd_vel(self, v: float, w: float) -> None:
        """Command forward speed (m/s) and turn rate (rad/s); non-finite values become a stop."""
        v, w = float(v), float(w)
        if not (math.isfinite(v) and math.isfinite(w)):
            v, w = 0.0, 0.0
        c = self.cfg
        self._cmd = (max(-c.max_lin, min(c.max_lin, v)), max(-c.max_ang, min(c.max_ang, w)))

    @property
    def cmd(self) -> tuple[float, float]:
        return self._cmd

    def set_pose(self, x: float, y: float, yaw: float) -> None:
        """Teleport (bench episodes): resets velocity, odometry and contact state."""
        self._check_free(x, y, "pose")
        self._pose = (float(x), float(y), wrap(float(yaw)))
        self._odom = self._pose
        self._cmd = self.velocity = (0.0, 0.0)
        self._touching = set()
        self._robot.set_pose(self._sapien_base_pose(self._pose))

    def _check_free(self, x: float, y: float, what: str) -> None:
        d, owner = self.obstacles.clearance(x, y)
        if d < self.cfg.radius:
            raise ValueError(f"robot {what} ({x:.3f}, {y:.3f}) overlaps {owner!r} "
                             f"(clearance {d:.3f} m < radius {self.cfg.radius} m)")

    # ---------------------------------------------------------------- motion
    @staticmethod
    def _arc(pose, v: float, w: float, dt: float) -> tuple[float, float, float]:
        x, y, th = pose
        if abs(w) < 1e-9:
            return x + v * dt * math.cos(th), y + v * dt * math.sin(th), th
        th1 = th + w * dt
        return x + v / w * (math.sin(th1) - math.sin(th)), y - v / w * (math.cos(th1) - math.cos(th)), th1

    def step(self, dt: float | None = None) -> None:
        """Advance by ``dt`` s: accelerate toward the command, move, stop at contact, integrate odometry."""
        c = self.cfg
        dt = c.physics_dt if dt is None else float(dt)
        if not dt > 0:
            raise ValueError(f"step dt must be > 0 s, got {dt}")
        v0, w0 = self.velocity
        vc, wc = self._cmd
        v = v0 + max(-c.max_lin_acc * dt, min(c.max_lin_acc * dt, vc - v0))
        w = w0 + max(-c.max_ang_acc * dt, min(c.max_ang_acc * dt, wc - w0))
        frac = 1.0
        if abs(v) > 1e-12:
            frac = self._free_fraction(v, w, dt)
        new = self._arc(self._pose, v, w, dt * frac)
        moved_v, moved_w = v * frac, w * frac
        if frac < 1.0:
            v = w = 0.0  # stopped at contact
        self._pose = (new[0], new[1], wrap(new[2]))
        self._integrate_odom(moved_v * dt, moved_w * dt)
        self.velocity = (v, w)
        self.t += dt
        if self._touching:  # a contact ends once the base is 1 cm clear of that obstacle
            near = self.obstacles.near(new[0], new[1], c.radius + 0.05)
            d = near.distances(np.array(new[0]), np.array(new[1])) if len(near) else np.zeros(0)
            close = {near.owners[i] for i in np.flatnonzero(d < c.radius + 0.01)}
            self._touching &= close
        # no PhysX step: the base is kinematic and nothing in the scene is dynamic; the SAPIEN body is
        # placed where the robot is just before a picture (render) -- 50 steps/s of PhysX were 25 % of a step

    def _free_fraction(self, v: float, w: float, dt: float) -> float:
        """Fraction of this step the footprint can sweep before touching anything (records contacts)."""
        r = self.cfg.radius
        dist = abs(v) * dt
        near = self.obstacles.near(self._pose[0], self._pose[1], r + dist + 0.02)
        if not len(near):
            return 1.0
        n = max(2, int(math.ceil(dist / 0.004)))
        fr = _FRACTIONS.get(n)
        if fr is None:
            fr = _FRACTIONS[n] = np.linspace(0.0, 1.0, n + 1)[1:]
        pts = np.array([self._arc(self._pose, v, w, dt * f)[:2] for f in fr])
        d = near.distances(pts[:, 0], pts[:, 1])  # (n, M)
        bad = d.min(axis=1) < r - 1e-6
        if not bad.any():
            return 1.0
        k = int(np.argmax(bad))
        lo, hi = (0.0 if k == 0 else fr[k - 1]), fr[k]
        for _ in range(12):
            mid = (lo + hi) / 2
            x, y, _ = self._arc(self._pose, v, w, dt * mid)
            if near.distances(np.array(x), np.array(y)).min() < r - 1e-6:
                hi = mid
            else:
                lo = mid
        x, y, _ = self._arc(self._pose, v, w, dt * hi)
        dd = near.distances(np.array(x), np.array(y))
        owner = near.owners[int(np.argmin(dd))]
        if owner not in self._touching:
            cx, cy = self._closest_point(near, int(np.argmin(dd)), x, y)
            ev = CollisionEvent(self.t + dt * lo, owner, (x, y), self._pose[2], (cx, cy))
            self.collisions.append(ev)
            log.info("collision with %s at (%.2f, %.2f)", owner, x, y)
        self._touching.add(owner)
        return lo

    @staticmethod
    def _closest_point(obs: Obstacles, i: int, x: float, y: float) -> tuple[float, float]:
        r = obs.rects[i]
        cth, sth = math.cos(r.yaw), math.sin(r.yaw)
        lx, ly = (x - r.cx) * cth + (y - r.cy) * sth, -(x - r.cx) * sth + (y - r.cy) * cth
        lx, ly = max(-r.hx, min(r.hx, lx)), max(-r.hy, min(r.hy, ly))
        return r.cx + lx * cth - ly * sth, r.cy + lx * sth + ly * cth

    def _integrate_odom(self, ds: float, dth: float) -> None:
        """Odometry: exact (relative to the odom origin) or with seeded noise on each increment."""
        c = self.cfg
        if c.odom_noise == 0 and c.odom_drift == 0:
            self._odom = self._pose
            return
        ds_n = ds * (1.0 + c.odom_noise * self._rng.standard_normal())
        dth_n = dth * (1.0 + c.odom_noise * self._rng.standard_normal())
        dth_n += c.odom_drift * math.sqrt(abs(ds)) * self._rng.standard_normal()
        x, y, th = self._odom
        mid = th + dth_n / 2
        self._odom = (x + ds_n * math.cos(mid), y + ds_n * math.sin(mid), wrap(th + dth_n))

    def odom_twist(self) -> tuple[float, float]:
        """Measured (v, w) as the wheel encoders see it."""
        return self.velocity

    # ---------------------------------------------------------------- sensors
    def scan(self, pose: tuple[float, float, float] | None = None) -> np.ndarray:
        """360 lidar ranges (m, float32) from base_link, ray i at +i deg; inf beyond range_max."""
        c = self.cfg
        x, y, yaw = self._pose if pose is None else pose
        near = self.obstacles.near(x, y, c.lidar_range_max)
        angles = yaw + np.arange(c.lidar_rays) * (2.0 * math.pi / c.lidar_rays)
        r, _ = near.raycast(x, y, angles, c.lidar_range_max)
        if c.lidar_noise > 0:
            fin = np.isfinite(r)
            r[fin] += c.lidar_noise * self._rng.standard_normal(int(fin.sum()))
        return r.astype(np.float32)

    def render(self, pose: tuple[float, float, float] | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rgb uint8 HxWx3, depth float32 HxW m (0 = nothing), seg int32 HxW object seg ids)."""
        if self._closed:
            raise RuntimeError("World is closed")
        pose = tuple(float(v) for v in (self._pose if pose is None else pose))
        if self._frame_cache is not None and self._frame_cache[0] == pose:
            # the scene is static but for the robot: the same camera pose gives the same picture
            return tuple(a.copy() for a in self._frame_cache[1])  # type: ignore[return-value]
        self._place_camera(pose)
        self._cull(pose)
        self._robot.set_pose(self._sapien_base_pose(self._pose))
        self._sp.update_render()
        self._cam.take_picture()
        frame = read_frame(self._cam, self._shader, self._seg_lut)
        self._frame_cache = (pose, frame)
        return tuple(a.copy() for a in frame)  # type: ignore[return-value]

    def _cull(self, pose: tuple[float, float, float]) -> None:
        """Hide objects surely outside the camera's view wedge or beyond ``cull_range`` (lavapipe draws everything)."""
        c = self.cfg
        if not self._cull_items:
            return
        if self._cull_state is None:
            self._cull_state = np.ones(len(self._cull_items), dtype=bool)
            a = np.array([[x, y, r] for _, x, y, r in self._cull_items])
            self._cull_xyr = a
        want = in_view_wedge(self._cull_xyr, pose, c.cull_range, c.hfov_deg)
        for i in np.flatnonzero(want != self._cull_state):
            rb = self._cull_items[i][0]
            if rb is not None:
                rb.enable() if want[i] else rb.disable()
        self._cull_state = want

    def close(self) -> None:
        """Release the SAPIEN scene."""
        self._closed = True
        self._cam = None
        self._robot = None
        self._sp = None

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

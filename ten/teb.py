"""TEB local planner: a timed elastic band of poses (x, y, theta) and time intervals dT.

The band from the robot pose to a local goal 3 m along the global path is
optimised (projected L-BFGS in numba, warm-started from the last band) for the weighted sum of
smoothness ||x_{k+1} - 2 x_k + x_{k-1}||^2, obstacle potential phi(d(x_k)) from
the costmap distance field, dynamics (v^2/vmax^2 + w^2/wmax^2 with penalties past
the velocity/acceleration limits), time sum(dT) and the diff-drive
non-holonomic constraint. The first band edge gives the command (v, w).
Cost and its gradient (local central differences) are compiled with numba.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ten.config import TenConfig
from ten.costmap import Costmap


@njit(cache=True, inline="always")
def _wrap(a):  # pragma: no cover - jitted
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _dist_grad(dist, ox, oy, res, x, y):  # pragma: no cover - jitted
    """Bilinear obstacle distance at (x, y) and its gradient (d, dd/dx, dd/dy); zeros outside the grid."""
    fx = (x - ox) / res - 0.5
    fy = (y - oy) / res - 0.5
    H, W = dist.shape
    if fx < 0.0 or fy < 0.0 or fx >= W - 1 or fy >= H - 1:
        return 0.0, 0.0, 0.0
    c = int(fx)
    r = int(fy)
    ax = fx - c
    ay = fy - r
    d00, d01, d10, d11 = dist[r, c], dist[r, c + 1], dist[r + 1, c], dist[r + 1, c + 1]
    d = (1 - ax) * (1 - ay) * d00 + ax * (1 - ay) * d01 + (1 - ax) * ay * d10 + ax * ay * d11
    gx = ((1 - ay) * (d01 - d00) + ay * (d11 - d10)) / res
    gy = ((1 - ax) * (d10 - d00) + ax * (d11 - d01)) / res
    return d, gx, gy


@njit(cache=True)
def _dist(dist, ox, oy, res, x, y):  # pragma: no cover - jitted
    """Bilinear obstacle distance (m) at (x, y); 0 outside the grid."""
    return _dist_grad(dist, ox, oy, res, x, y)[0]


@njit(cache=True)
def _cost_range(X, Y, TH, DT, lo, hi, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """Sum of band cost terms touching poses lo..hi (inclusive)."""
    N = X.shape[0]
    w_s, w_o, w_v, w_l, w_t, w_k, w_f = P[0], P[1], P[2], P[3], P[4], P[5], P[6]
    vmax, wmax, amax, clear = P[7], P[8], P[9], P[10]
    lo = max(lo, 0)
    hi = min(hi, N - 1)
    c = 0.0
    for k in range(max(lo, 1), hi + 1):  # obstacle potential (start pose is fixed)
        d = _dist(dist, ox, oy, res, X[k], Y[k])
        if d < clear:
            c += w_o * (clear - d) ** 2
    for k in range(max(lo, 1), min(hi, N - 2) + 1):  # smoothness
        ax = X[k + 1] - 2 * X[k] + X[k - 1]
        ay = Y[k + 1] - 2 * Y[k] + Y[k - 1]
        c += w_s * (ax * ax + ay * ay)
    for k in range(lo, min(hi, N - 2) + 1):  # edges k -> k+1
        dx = X[k + 1] - X[k]
        dy = Y[k + 1] - Y[k]
        dt = DT[k]
        ck = math.cos(TH[k])
        sk = math.sin(TH[k])
        proj = dx * ck + dy * sk
        ds = math.sqrt(dx * dx + dy * dy)
        v = ds / dt if proj >= 0 else -ds / dt
        om = _wrap(TH[k + 1] - TH[k]) / dt
        c += w_v * (v * v / (vmax * vmax) + om * om / (wmax * wmax))
        ev = abs(v) - vmax
        if ev > 0:
            c += w_l * ev * ev
        eo = abs(om) - wmax
        if eo > 0:
            c += w_l * eo * eo
        nh = (ck + math.cos(TH[k + 1])) * dy - (sk + math.sin(TH[k + 1])) * dx
        c += w_k * nh * nh
        if proj < 0:
            c += w_f * proj * proj
        c += w_t * dt
        # acceleration between edge k-1 and k (edge -1 = current velocity)
        if k == 0:
            vp = v0
            tacc = dt
        else:
            dxp = X[k] - X[k - 1]
            dyp = Y[k] - Y[k - 1]
            pp = dxp * math.cos(TH[k - 1]) + dyp * math.sin(TH[k - 1])
            dsp = math.sqrt(dxp * dxp + dyp * dyp)
            vp = dsp / DT[k - 1] if pp >= 0 else -dsp / DT[k - 1]
            tacc = 0.5 * (dt + DT[k - 1])
        ea = abs(v - vp) / tacc - amax
        if ea > 0:
            c += w_l * ea * ea
    return c


@njit(cache=True)
def _unpack(z, N, x0, y0, t0, xg, yg, tg):  # pragma: no cover - jitted
    """Band arrays X, Y, TH (N) and DT (N-1) from z, with the fixed start and goal poses."""
    m = N - 2
    X = np.empty(N)
    Y = np.empty(N)
    TH = np.empty(N)
    X[0], Y[0], TH[0] = x0, y0, t0
    X[N - 1], Y[N - 1], TH[N - 1] = xg, yg, tg
    X[1:N - 1] = z[0:m]
    Y[1:N - 1] = z[m:2 * m]
    TH[1:N - 1] = z[2 * m:3 * m]
    DT = z[3 * m:3 * m + N - 1].copy()
    return X, Y, TH, DT


@njit(cache=True)
def _f(z, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """Total cost only: what a line-search trial needs (the gradient is 8N cost evaluations more)."""
    X, Y, TH, DT = _unpack(z, N, x0, y0, t0, xg, yg, tg)
    return _cost_range(X, Y, TH, DT, 0, N - 1, v0, P, dist, ox, oy, res)


@njit(cache=True)
def _fg(z, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """Total cost and central-difference gradient wrt z = [x_1..x_{N-2}, y_.., th_.., dt_0..dt_{N-2}]:
    the reference ``_fg_exact`` is tested against (the optimiser uses that one)."""
    m = N - 2
    X, Y, TH, DT = _unpack(z, N, x0, y0, t0, xg, yg, tg)
    f = _cost_range(X, Y, TH, DT, 0, N - 1, v0, P, dist, ox, oy, res)
    g = np.zeros(z.shape[0])
    h = 1e-6
    for j in range(m):
        k = j + 1
        for q in range(3):
            arr = X if q == 0 else (Y if q == 1 else TH)
            old = arr[k]
            arr[k] = old + h
            fp = _cost_range(X, Y, TH, DT, k - 2, k + 2, v0, P, dist, ox, oy, res)
            arr[k] = old - h
            fm = _cost_range(X, Y, TH, DT, k - 2, k + 2, v0, P, dist, ox, oy, res)
            arr[k] = old
            g[q * m + j] = (fp - fm) / (2 * h)
    for k in range(N - 1):
        old = DT[k]
        DT[k] = old + h
        fp = _cost_range(X, Y, TH, DT, k - 1, k + 2, v0, P, dist, ox, oy, res)
        DT[k] = old - h
        fm = _cost_range(X, Y, TH, DT, k - 1, k + 2, v0, P, dist, ox, oy, res)
        DT[k] = old
        g[3 * m + k] = (fp - fm) / (2 * h)
    return f, g


@njit(cache=True)
def _fg_exact(z, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """The cost of ``_cost_range`` over the whole band and its analytic gradient wrt z (as ``_fg``, whose
    central differences cost 8N partial cost evaluations per call: 4x the time of this one pass)."""
    m = N - 2
    X, Y, TH, DT = _unpack(z, N, x0, y0, t0, xg, yg, tg)
    w_s, w_o, w_v, w_l, w_t, w_k, w_f = P[0], P[1], P[2], P[3], P[4], P[5], P[6]
    vmax, wmax, amax, clear = P[7], P[8], P[9], P[10]
    gX = np.zeros(N)
    gY = np.zeros(N)
    gT = np.zeros(N)
    gD = np.zeros(N - 1)
    f = 0.0
    for k in range(1, N):  # obstacle potential
        d, ddx, ddy = _dist_grad(dist, ox, oy, res, X[k], Y[k])
        if d < clear:
            f += w_o * (clear - d) ** 2
            a = -2.0 * w_o * (clear - d)
            gX[k] += a * ddx
            gY[k] += a * ddy
    for k in range(1, N - 1):  # smoothness
        ax = X[k + 1] - 2 * X[k] + X[k - 1]
        ay = Y[k + 1] - 2 * Y[k] + Y[k - 1]
        f += w_s * (ax * ax + ay * ay)
        gX[k + 1] += 2 * w_s * ax
        gX[k] -= 4 * w_s * ax
        gX[k - 1] += 2 * w_s * ax
        gY[k + 1] += 2 * w_s * ay
        gY[k] -= 4 * w_s * ay
        gY[k - 1] += 2 * w_s * ay
    vp = v0  # previous edge's velocity and its partials (dx, dy, dt of that edge)
    vp_dx = vp_dy = vp_dt = 0.0
    for k in range(N - 1):
        dx = X[k + 1] - X[k]
        dy = Y[k + 1] - Y[k]
        dt = DT[k]
        ck = math.cos(TH[k])
        sk = math.sin(TH[k])
        c1 = math.cos(TH[k + 1])
        s1 = math.sin(TH[k + 1])
        proj = dx * ck + dy * sk
        ds = math.sqrt(dx * dx + dy * dy)
        sg = 1.0 if proj >= 0 else -1.0
        v = sg * ds / dt
        if ds > 1e-12:
            v_dx, v_dy = sg * dx / ds / dt, sg * dy / ds / dt
        else:  # the limit central differences see: motion along the heading
            v_dx, v_dy = ck / dt, sk / dt
        v_dt = -v / dt
        om = _wrap(TH[k + 1] - TH[k]) / dt
        # d cost / d v, d om, and direct partials wrt dx, dy, th_k, th_k1, dt
        Gv = 2 * w_v * v / (vmax * vmax)
        Go = 2 * w_v * om / (wmax * wmax)
        f += w_v * (v * v / (vmax * vmax) + om * om / (wmax * wmax))
        ev = abs(v) - vmax
        if ev > 0:
            f += w_l * ev * ev
            Gv += 2 * w_l * ev * (1.0 if v >= 0 else -1.0)
        eo = abs(om) - wmax
        if eo > 0:
            f += w_l * eo * eo
            Go += 2 * w_l * eo * (1.0 if om >= 0 else -1.0)
        Gdx = Gdy = Gt0 = Gt1 = 0.0
        Gdt = w_t
        f += w_t * dt
        nh = (ck + c1) * dy - (sk + s1) * dx
        f += w_k * nh * nh
        a = 2 * w_k * nh
        Gdy += a * (ck + c1)
        Gdx -= a * (sk + s1)
        Gt0 += a * (-sk * dy - ck * dx)
        Gt1 += a * (-s1 * dy - c1 * dx)
        if proj < 0:
            f += w_f * proj * proj
            a = 2 * w_f * proj
            Gdx += a * ck
            Gdy += a * sk
            Gt0 += a * (-dx * sk + dy * ck)
        # acceleration between the previous edge (or the current velocity) and this one
        tacc = dt if k == 0 else 0.5 * (dt + DT[k - 1])
        dv = v - vp
        ea = abs(dv) / tacc - amax
        if ea > 0:
            f += w_l * ea * ea
            a = 2 * w_l * ea
            gvv = a * (1.0 if dv >= 0 else -1.0) / tacc  # d cost / d v (and minus that wrt vp)
            gta = -a * abs(dv) / (tacc * tacc)  # d cost / d tacc
            Gv += gvv
            if k == 0:
                Gdt += gta
            else:
                Gdt += 0.5 * gta
                gD[k - 1] += 0.5 * gta - gvv * vp_dt
                gX[k] += -gvv * vp_dx
                gX[k - 1] -= -gvv * vp_dx
                gY[k] += -gvv * vp_dy
                gY[k - 1] -= -gvv * vp_dy
        Gdx += Gv * v_dx
        Gdy += Gv * v_dy
        Gdt += Gv * v_dt + Go * (-om / dt)
        Gt1 += Go / dt
        Gt0 -= Go / dt
        gX[k + 1] += Gdx
        gX[k] -= Gdx
        gY[k + 1] += Gdy
        gY[k] -= Gdy
        gT[k] += Gt0
        gT[k + 1] += Gt1
        gD[k] += Gdt
        vp, vp_dx, vp_dy, vp_dt = v, v_dx, v_dy, v_dt
    g = np.empty(z.shape[0])
    g[0:m] = gX[1:N - 1]
    g[m:2 * m] = gY[1:N - 1]
    g[2 * m:3 * m] = gT[1:N - 1]
    g[3 * m:3 * m + N - 1] = gD
    return f, g


@njit(cache=True)
def _lbfgs(z, lo, hi, iters, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """Projected L-BFGS (memory 8) with Armijo backtracking; bounds lo..hi per variable."""
    n = z.shape[0]
    M = 8
    S = np.zeros((M, n))
    Yv = np.zeros((M, n))
    rho = np.zeros(M)
    alpha = np.zeros(M)
    z = np.minimum(np.maximum(z, lo), hi)
    f, g = _fg_exact(z, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res)
    cnt = 0
    head = 0
    for it in range(iters):
        q = g.copy()
        for j in range(cnt):  # two-loop recursion, newest first
            i = (head - 1 - j) % M
            alpha[i] = rho[i] * np.dot(S[i], q)
            q -= alpha[i] * Yv[i]
        if cnt > 0:
            i = (head - 1) % M
            gamma = np.dot(S[i], Yv[i]) / max(np.dot(Yv[i], Yv[i]), 1e-12)
            q *= gamma
        else:
            q *= 1e-3 / max(np.sqrt(np.dot(g, g)), 1e-12) if np.dot(g, g) > 1.0 else 1e-3
        for j in range(cnt - 1, -1, -1):
            i = (head - 1 - j) % M
            b = rho[i] * np.dot(Yv[i], q)
            q += (alpha[i] - b) * S[i]
        d = -q
        if np.dot(d, g) >= 0:  # not a descent direction: fall back to steepest descent
            d = -g * (1e-3 / max(np.sqrt(np.dot(g, g)), 1e-12))
            cnt = 0
        step = 1.0
        ok = False
        for _ in range(12):  # Armijo backtracking on the cost alone; the gradient only at the accepted point
            zn = np.minimum(np.maximum(z + step * d, lo), hi)
            fn = _f(zn, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res)
            if fn <= f + 1e-4 * np.dot(g, zn - z):
                ok = True
                break
            step *= 0.5
        if not ok:
            break
        fn, gn = _fg_exact(zn, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res)
        s = zn - z
        yv = gn - g
        sy = np.dot(s, yv)
        if sy > 1e-12:
            S[head] = s
            Yv[head] = yv
            rho[head] = 1.0 / sy
            head = (head + 1) % M
            cnt = min(cnt + 1, M)
        conv = abs(f - fn) < 1e-9 * max(1.0, abs(f))
        z, f, g = zn, fn, gn
        if conv:
            break
    return z, f


@dataclass
class TebResult:
    """Command from the band plus whether the optimised band is collision-free."""
    v: float
    w: float
    feasible: bool
    band: np.ndarray  # (N, 3) poses
    dt: np.ndarray    # (N-1,) s
    reason: str = ""


def local_goal(path: np.ndarray, pose, horizon: float) -> tuple[np.ndarray, int, bool]:
    """Point on the path ``horizon`` m past the point nearest the robot; (point, index, is_path_end)."""
    d = np.linalg.norm(path - np.asarray(pose[:2]), axis=1)
    i0 = int(np.argmin(d))
    seg = np.linalg.norm(np.diff(path[i0:], axis=0), axis=1)
    s = np.cumsum(seg)
    j = int(np.searchsorted(s, horizon))
    idx = min(i0 + j + 1, len(path) - 1) if len(seg) else i0
    return path[idx], idx, idx == len(path) - 1


class TebPlanner:
    """Warm-started timed elastic band; call :meth:`plan` once per control cycle."""

    name = "teb"

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.t = cfg.teb
        self.band: np.ndarray | None = None
        self.dt: np.ndarray | None = None
        self.last_band_size = 0
        self.P = np.array([self.t.w_smooth, self.t.w_obstacle, self.t.w_velocity, self.t.w_limits,
                           self.t.w_time, self.t.w_kinematic, self.t.w_forward,
                           cfg.max_vel, cfg.max_ang, cfg.max_acc, self.t.obstacle_clearance], np.float64)

    def reset(self) -> None:
        self.band = None
        self.dt = None

    def _initial_band(self, pose, goal_xyt, path: np.ndarray, i_goal: int) -> tuple[np.ndarray, np.ndarray]:
        """Band poses from the warm band if it still fits, else along the global path."""
        d = np.linalg.norm(path[: i_goal + 1] - np.asarray(pose[:2]), axis=1)
        i0 = int(np.argmin(d))
        pts = np.vstack([np.asarray(pose[:2])[None], path[i0 + 1: i_goal + 1]])
        if self.band is not None and np.linalg.norm(self.band[-1, :2] - goal_xyt[:2]) < 0.3:
            k = int(np.argmin(np.linalg.norm(self.band[:, :2] - np.asarray(pose[:2]), axis=1)))
            pts = np.vstack([np.asarray(pose[:2])[None], self.band[k + 1:-1, :2], np.asarray(goal_xyt[:2])[None]])
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        L = float(s[-1])
        n = int(np.clip(math.ceil(L / self.t.pose_spacing) + 1, self.t.min_poses, self.t.max_poses))
        q = np.linspace(0.0, L, n)
        xs = np.interp(q, s, pts[:, 0]) if L > 1e-9 else np.full(n, pose[0])
        ys = np.interp(q, s, pts[:, 1]) if L > 1e-9 else np.full(n, pose[1])
        xs[-1], ys[-1] = goal_xyt[0], goal_xyt[1]
        th = np.empty(n)
        th[0] = pose[2]
        for k in range(1, n - 1):
            th[k] = math.atan2(ys[k + 1] - ys[k - 1], xs[k + 1] - xs[k - 1])
        th[-1] = goal_xyt[2]
        dt = np.full(n - 1, max(L / max(n - 1, 1) / self.cfg.max_vel, self.t.dt_min))
        return np.stack([xs, ys, th], axis=1), dt

    def plan(self, pose, vel, path: np.ndarray, cm: Costmap, goal_yaw: float | None = None) -> TebResult:
        """Optimise the band along ``path`` (M, 2) and return the first command."""
        pose = np.asarray(pose, np.float64)
        path = np.asarray(path, np.float64)
        if path.ndim != 2 or path.shape[0] < 1 or path.shape[1] != 2 or not np.all(np.isfinite(path)):
            raise ValueError(f"path must be a finite (M, 2) array, got shape {path.shape}")
        if not np.all(np.isfinite(pose)):
            raise ValueError(f"pose must be finite, got {pose}")
        gp, ig, is_end = local_goal(path, pose, self.t.horizon)
        if is_end and goal_yaw is not None:
            g_th = float(goal_yaw)
        else:
            j0, j1 = max(ig - 3, 0), min(ig + 3, len(path) - 1)
            g_th = math.atan2(path[j1, 1] - path[j0, 1], path[j1, 0] - path[j0, 0]) if j1 > j0 else pose[2]
        goal = np.array([gp[0], gp[1], g_th])
        band, dt = self._initial_band(pose, goal, path, ig)
        N = len(band)
        m = N - 2
        # unwrap headings so the optimiser sees continuous angles
        th = band[:, 2].copy()
        for k in range(1, N):
            th[k] = th[k - 1] + ((th[k] - th[k - 1] + math.pi) % (2 * math.pi) - math.pi)
        z0 = np.concatenate([band[1:-1, 0], band[1:-1, 1], th[1:-1], dt])
        lo = np.concatenate([np.full(3 * m, -np.inf), np.full(N - 1, self.t.dt_min)])
        hi = np.concatenate([np.full(3 * m, np.inf), np.full(N - 1, self.t.dt_max)])
        z, _ = _lbfgs(z0, lo, hi, self.t.iterations, N, pose[0], pose[1], pose[2], goal[0], goal[1], th[-1],
                      float(vel[0]), self.P, cm.dist, cm.origin[0], cm.origin[1], cm.resolution)
        out = np.empty((N, 3))
        out[0] = (pose[0], pose[1], pose[2])
        out[-1] = (goal[0], goal[1], th[-1])
        out[1:-1, 0], out[1:-1, 1], out[1:-1, 2] = z[:m], z[m:2 * m], z[2 * m:3 * m]
        dts = z[3 * m:]
        self.band, self.dt, self.last_band_size = out, dts, N
        dx, dy = out[1, 0] - out[0, 0], out[1, 1] - out[0, 1]
        v = (dx * math.cos(pose[2]) + dy * math.sin(pose[2])) / dts[0]
        w = ((out[1, 2] - out[0, 2] + math.pi) % (2 * math.pi) - math.pi) / dts[0]
        v = float(np.clip(v, -self.cfg.max_vel, self.cfg.max_vel))
        w = float(np.clip(w, -self.cfg.max_ang, self.cfg.max_ang))
        r_hit = self.cfg.robot_radius
        dmin = min(cm.distance_at(p[0], p[1]) for p in out[1:min(N, 6)])
        feasible = dmin > r_hit
        return TebResult(v, w, feasible, out, dts, "" if feasible else
                         f"band passes {dmin:.2f} m from an obstacle (robot radius {r_hit:.3f} m)")


def warmup() -> None:
    """Compile or load the band cost so the first cycle is fast."""
    cfg = TenConfig()
    from ten.costmap import build_costmap
    cm = build_costmap(np.zeros((20, 20), bool), 0.05, (0.0, 0.0), cfg)
    TebPlanner(cfg).plan((0.2, 0.5, 0.0), (0.0, 0.0), np.array([[0.2, 0.5], [0.8, 0.5]]), cm)


warmup()

"""The timed elastic band's cost, its gradient and the minimiser (numba): the numerics of ten.teb.

Variables z = [x_1..x_{N-2}, y_.., th_.., dt_0..dt_{N-2}]: the inner band poses and every time
interval (start and goal poses are fixed). Cost terms: smoothness, obstacle potential from the
costmap's distance field, velocity and limit penalties, acceleration, time and the diff-drive
non-holonomic constraint. ``_fg_exact`` gives the cost with its analytic gradient.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from agent.core.geometry import wrap

# the one wrap, compiled for the band's loops: the same expression as agent.core.geometry.wrap (numba's float
# modulo has Python's semantics, so the jitted and the Python wrap agree bit for bit)
_wrap = njit(cache=True, inline="always")(wrap)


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
def _cost(X, Y, TH, DT, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """The band cost: the sum of all its terms."""
    N = X.shape[0]
    w_s, w_o, w_v, w_l, w_t, w_k, w_f = P[0], P[1], P[2], P[3], P[4], P[5], P[6]
    vmax, wmax, amax, clear = P[7], P[8], P[9], P[10]
    c = 0.0
    for k in range(1, N):  # obstacle potential (start pose is fixed)
        d = _dist(dist, ox, oy, res, X[k], Y[k])
        if d < clear:
            c += w_o * (clear - d) ** 2
    for k in range(1, N - 1):  # smoothness
        ax = X[k + 1] - 2 * X[k] + X[k - 1]
        ay = Y[k + 1] - 2 * Y[k] + Y[k - 1]
        c += w_s * (ax * ax + ay * ay)
    for k in range(N - 1):  # edges k -> k+1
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
    """Total cost only: what a line-search trial needs."""
    X, Y, TH, DT = _unpack(z, N, x0, y0, t0, xg, yg, tg)
    return _cost(X, Y, TH, DT, v0, P, dist, ox, oy, res)


@njit(cache=True)
def _fg_exact(z, N, x0, y0, t0, xg, yg, tg, v0, P, dist, ox, oy, res):  # pragma: no cover - jitted
    """``_f`` and its analytic gradient wrt z in one pass (central differences would take 8N cost
    evaluations; tests/test_ten_units.py checks the two agree)."""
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

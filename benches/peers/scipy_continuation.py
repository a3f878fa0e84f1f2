#!/usr/bin/env python3
"""The continuation a SciPy user would write, step for step as `pendula
continue` does: single shooting with the monodromy matrix from the
variational equations (solve_ivp, DOP853, rtol 1e-12, atol 1e-14); the unit
tangent from the bordered system [J; t_prev^T] t = (0, 1); a predictor along
it; Gauss-Newton on (F, t^T (z - z_pred)) = 0 by least squares (numpy lstsq),
at most 12 iterations, stopped at |F| < 1e-11 (1 + |x|); dF/dlambda by
central differences (h = 1e-6 (1 + |lambda|)); the step x1.5 after at most 3
iterations, x0.7 after more than 6, halved after a failure or a turn of the
tangent (cosine below 0.9), within [H/1e4, 4H]; folds located where the
tangent's lambda component changes sign (Illinois method on the step's
arclength) and period doublings where det(M + I) does. The branches are those
of `cargo bench --bench continuation`:

    duffing   X'' = f cos t - Omega^2 X - delta X' - beta3 X^3 / mu^2, Omega from
              1.6 toward 0.2 at delta = 0.1, beta3 = 1, f = 0.1, mu = 1, from rest,
              H = 0.004, 200 points
    backbone  q'' = -mu sin(q / mu), mu = 1, the turning point q(0) = A from
              A = 0.05 toward 3.0, x = (q(0), q'(0), T), H = 0.005, 100 points

    python3 scipy_continuation.py duffing|backbone

Prints the seconds of the continuation, the number of points, the folds and
the period doublings (their lambda values) on one line.
"""

import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-12, 1e-14


def duffing(omega, delta=0.1, beta3=1.0, f=0.1, mu=1.0):
    def rhs(t, y):
        return [y[1], f * math.cos(t) - omega**2 * y[0] - delta * y[1] - beta3 * y[0] ** 3 / mu**2]

    def jac(t, y):
        return np.array([[0.0, 1.0], [-omega**2 - 3.0 * beta3 * y[0] ** 2 / mu**2, -delta]])

    return rhs, jac


def pendulum(mu=1.0):
    def rhs(t, y):
        return [y[1], -mu * math.sin(y[0] / mu)]

    def jac(t, y):
        return np.array([[0.0, 1.0], [-math.cos(y[0] / mu), 0.0]])

    return rhs, jac


def flow(rhs, jac, period, y0, variational):
    n = len(y0)
    if variational:
        def f(t, z):
            dm = jac(t, z[:n]) @ z[n:].reshape(n, n)
            return np.concatenate((rhs(t, z[:n]), dm.ravel()))
        z0 = np.concatenate((y0, np.eye(n).ravel()))
    else:
        f, z0 = rhs, np.asarray(y0, dtype=float)
    sol = solve_ivp(f, (0.0, period), z0, method="DOP853", rtol=RTOL, atol=ATOL)
    z = sol.y[:, -1]
    return z[:n], (z[n:].reshape(n, n) if variational else None)


class Forced:
    """x = y0, F = Phi_2pi(y0) - y0 (the Duffing branch in Omega)."""

    def __init__(self):
        self.m = 2

    def evaluate(self, x, lam, jacobian=True):
        rhs, jac = duffing(lam)
        end, mono = flow(rhs, jac, 2.0 * math.pi, x, jacobian)
        f = end - x
        return f, (mono - np.eye(2) if jacobian else None), mono


class Backbone:
    """x = (q0, q0', T), F = (Phi_T(y0) - y0, q0', q0 - lambda)."""

    def __init__(self):
        self.m = 3

    def evaluate(self, x, lam, jacobian=True):
        rhs, jac = pendulum()
        y, t = x[:2], x[2]
        end, mono = flow(rhs, jac, t, y, jacobian)
        f = np.concatenate((end - y, [y[1], y[0] - lam]))
        if not jacobian:
            return f, None, None
        fx = np.zeros((4, 3))
        fx[:2, :2] = mono - np.eye(2)
        fx[:2, 2] = rhs(t, end)
        fx[2, 1] = 1.0
        fx[3, 0] = 1.0
        return f, fx, mono


def full_jacobian(p, z):
    m = p.m
    x, lam = z[:m], z[m]
    f, fx, mono = p.evaluate(x, lam)
    d = 1e-6 * (1.0 + abs(lam))
    up, _, _ = p.evaluate(x, lam + d, False)
    down, _, _ = p.evaluate(x, lam - d, False)
    return f, np.column_stack((fx, (up - down) / (2.0 * d))), mono


def correct(p, pred, t, tol=1e-11):
    z = pred.copy()
    m = p.m
    for k in range(12):
        f, j, mono = full_jacobian(p, z)
        res = np.max(np.abs(f))
        scale = 1.0 + np.max(np.abs(z[:m]))
        arc = -t @ (z - pred)
        if not np.isfinite(res):
            break
        if res < tol * scale and abs(arc) < 1e-9 * (1.0 + np.linalg.norm(z)):
            return z, k, j, mono
        a = np.vstack((j, t))
        b = np.concatenate((-f, [arc]))
        z = z + np.linalg.lstsq(a, b, rcond=None)[0]
    raise RuntimeError("no convergence")


def tangent(j, prev):
    a = np.vstack((j, prev))
    b = np.zeros(a.shape[0])
    b[-1] = 1.0
    t = np.linalg.lstsq(a, b, rcond=None)[0]
    return t / np.linalg.norm(t)


def tests(t, mono):
    return t[-1], np.linalg.det(mono + np.eye(len(mono)))


def point(p, pred, prev):
    z, k, j, mono = correct(p, pred, prev)
    t = tangent(j, prev)
    return z, t, tests(t, mono), k


def locate(p, za, ta, ga, gb, h, which):
    lo, hi, side = (0.0, ga), (h, gb), 0
    at = None
    for _ in range(40):
        if abs(hi[0] - lo[0]) < 1e-10 * (1.0 + h):
            break
        s = (lo[0] * hi[1] - hi[0] * lo[1]) / (hi[1] - lo[1])
        if not (min(lo[0], hi[0]) < s < max(lo[0], hi[0])):
            s = 0.5 * (lo[0] + hi[0])
        z, _, g, _ = point(p, za + s * ta, ta)
        g = g[which]
        if g * lo[1] > 0.0:
            lo = (s, g)
            if side == -1:
                hi = (hi[0], hi[1] * 0.5)
            side = -1
        else:
            hi = (s, g)
            if side == 1:
                lo = (lo[0], lo[1] * 0.5)
            side = 1
        at = z
        if g == 0.0:
            break
    return at[-1]


def run(p, x0, lam0, to, step, max_points):
    m = p.m
    seed = np.zeros(m + 1)
    seed[m] = math.copysign(1.0, to - lam0)
    za, ta, ga, _ = point(p, np.concatenate((x0, [lam0])), seed)
    points, folds, doublings = 1, [], []
    h, lo, hi = step, min(lam0, to), max(lam0, to)
    while points < max_points:
        try:
            zb, tb, gb, k = point(p, za + h * ta, ta)
            if ta @ tb <= 0.9:
                raise RuntimeError("turn")
        except (RuntimeError, np.linalg.LinAlgError):
            h *= 0.5
            if h < step * 1e-4:
                break
            continue
        for which, out in ((0, folds), (1, doublings)):
            if ga[which] * gb[which] < 0.0:
                out.append(locate(p, za, ta, ga[which], gb[which], h, which))
        points += 1
        za, ta, ga = zb, tb, gb
        h = min(h * 1.5, 4.0 * step) if k <= 3 else (h if k <= 6 else max(h * 0.7, step * 1e-4))
        if not lo <= za[m] <= hi:
            break
    return points, folds, doublings


def main():
    which = sys.argv[1]
    start = time.perf_counter()
    if which == "duffing":
        p = Forced()
        rhs, jac = duffing(1.6)
        # the first orbit: Newton from rest at Omega = 1.6
        y = np.zeros(2)
        for _ in range(30):
            end, mono = flow(rhs, jac, 2.0 * math.pi, y, True)
            g = end - y
            if np.max(np.abs(g)) < 1e-11 * (1.0 + np.max(np.abs(y))):
                break
            y = y + np.linalg.solve(mono - np.eye(2), -g)
        points, folds, doublings = run(p, y, 1.6, 0.2, 0.004, 200)
    else:
        p = Backbone()
        points, folds, doublings = run(p, np.array([0.05, 0.0, 2.0 * math.pi]), 0.05, 3.0, 0.005, 100)
    seconds = time.perf_counter() - start
    fmt = lambda v: ",".join(f"{x:.6f}" for x in v) or "-"
    print(f"{seconds:.6f} {points} {fmt(folds)} {fmt(doublings)}")


if __name__ == "__main__":
    main()

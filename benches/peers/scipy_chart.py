#!/usr/bin/env python3
"""The chart a SciPy user would write, cell by cell as `pendula chart` does:
at each cell Newton shooting for the periodic orbit with the monodromy
matrix from the variational equations (solve_ivp, DOP853, rtol 1e-12,
atol 1e-14), at most 12 iterations, stopped when |Phi_T(y) - y| < 1e-11
(1 + |y|) in the max norm, then the Floquet multipliers (numpy.linalg.eigvals)
and the class: stable when no modulus exceeds 1 + 1e-6. The cells are those
of `cargo bench --bench chart`:

    model1   phi'' = -Omega^2 mu sin(phi/mu) + cos(phi/mu) sin(t) - nu cos(t) sin(phi/mu)
             at mu = 5, Omega = 0.3..2.5 (12) x nu = 0..2 (5), period 2 pi,
             from [0, 1/(Omega^2 - 1)]
    mathieu  w'' = -(a - 2 q cos 2z) w, a = -1..6 (15) x q = 0.25..2 (4),
             period pi, from rest

    python3 scipy_chart.py model1|mathieu

Prints the seconds of the whole chart, the number of cells, and the classes
row after row (s stable, u unstable, f failed) on one line.
"""

import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def grid(lo, hi, n):
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)]


def model1(omega, nu, mu=5.0):
    def f(t, z):
        phi, dphi = z[0], z[1]
        s, c = math.sin(phi / mu), math.cos(phi / mu)
        j = -omega**2 * c - s * math.sin(t) / mu - nu * math.cos(t) * c / mu
        m = z[2:].reshape(2, 2)
        jac = np.array([[0.0, 1.0], [j, 0.0]])
        dm = jac @ m
        return np.concatenate(([dphi, -omega**2 * mu * s + c * math.sin(t) - nu * math.cos(t) * s], dm.ravel()))

    return f, 2.0 * math.pi, np.array([0.0, 1.0 / (omega**2 - 1.0)])


def mathieu(a, q):
    def f(t, z):
        k = a - 2.0 * q * math.cos(2.0 * t)
        m = z[2:].reshape(2, 2)
        jac = np.array([[0.0, 1.0], [-k, 0.0]])
        return np.concatenate(([z[1], -k * z[0]], (jac @ m).ravel()))

    return f, math.pi, np.zeros(2)


def cell(f, period, y):
    n = len(y)
    for _ in range(12):
        z0 = np.concatenate((y, np.eye(n).ravel()))
        sol = solve_ivp(f, (0.0, period), z0, method="DOP853", rtol=1e-12, atol=1e-14)
        if not sol.success:
            return "f"
        z = sol.y[:, -1]
        g = z[:n] - y
        m = z[n:].reshape(n, n)
        if np.max(np.abs(g)) < 1e-11 * (1.0 + np.max(np.abs(y))):
            lam = np.max(np.abs(np.linalg.eigvals(m)))
            return "s" if lam <= 1.0 + 1e-6 else "u"
        try:
            y = y + np.linalg.solve(m - np.eye(n), -g)
        except np.linalg.LinAlgError:
            return "f"
    return "f"


def main():
    which = sys.argv[1]
    if which == "model1":
        cells = [model1(o, v) for v in grid(0.0, 2.0, 5) for o in grid(0.3, 2.5, 12)]
    else:
        cells = [mathieu(a, q) for q in grid(0.25, 2.0, 4) for a in grid(-1.0, 6.0, 15)]
    start = time.perf_counter()
    classes = "".join(cell(*c) for c in cells)
    print(f"{time.perf_counter() - start:.6f} {len(cells)} {classes}")


if __name__ == "__main__":
    main()

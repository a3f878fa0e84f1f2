#!/usr/bin/env python3
"""SciPy's DOP853 on the same problem as `cargo bench --bench integrate --
integrate_model1`: the exact scaled model-1 equation

    phi'' = -Omega^2 mu sin(phi/mu) + cos(phi/mu) sin(tau) - nu cos(tau) sin(phi/mu)

at Omega = 2.5, nu = 0.8, mu = 5 over tau in [0, 200 pi], rtol = atol = R, from
the initial state given on the command line (the closed-form series at tau = 0,
which `cargo run --release --example integrate_model1` prints).

    python3 scipy_dop853.py RTOL PHI0 PHI_T0 [REPEATS]

Prints the median seconds of REPEATS runs (default 5), the number of right-hand
side evaluations and phi(200 pi).
"""

import math
import statistics
import sys
import time

from scipy.integrate import solve_ivp

OMEGA, NU, MU = 2.5, 0.8, 5.0


def rhs(tau, y):
    phi, dphi = y
    s, c = math.sin(phi / MU), math.cos(phi / MU)
    return [dphi, -OMEGA**2 * MU * s + c * math.sin(tau) - NU * math.cos(tau) * s]


def main():
    rtol = float(sys.argv[1])
    y0 = [float(sys.argv[2]), float(sys.argv[3])]
    repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    t_end = 200.0 * math.pi
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=rtol)
        times.append(time.perf_counter() - start)
        assert sol.success, sol.message
    print(f"{statistics.median(times):.6f} {sol.nfev} {sol.y[0, -1]:.12f}")


if __name__ == "__main__":
    main()

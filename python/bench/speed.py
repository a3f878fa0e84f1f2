"""Python against Rust and SciPy, side by side in one run (not a test).

    target/py-venv/bin/python python/bench/speed.py [--pendula target/release/pendula]

Run it alone: it starts the command line, which waits while another process
uses Symbolica.

1. A 10^4-cell chart (Mathieu, 100 x 100) through Python (pendula.chart) and
   through the command line (the same library call, in Rust), threads=1.
2. A branch of 200 points (the pendulum's backbone, step 0.02) both ways.
3. The chart a SciPy user would write: per cell, the monodromy matrix by
   solve_ivp (DOP853, rtol 1e-10) and its eigenvalues, timed on a sample
   of cells and scaled to the grid, one core.
Prints a Markdown table with the machine and the date.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import pendula

ROOT = Path(__file__).resolve().parents[2]
MATHIEU = ROOT / "derivations" / "mathieu.toml"
PENDULUM = ROOT / "derivations" / "simple_pendulum.toml"


def best(f, n=3):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def scipy_chart(cells):
    for a, q in cells:
        f = lambda t, y: [y[1], -(a - 2 * q * np.cos(2 * t)) * y[0]]  # noqa: E731
        cols = [solve_ivp(f, (0, np.pi), e, method="DOP853", rtol=1e-10, atol=1e-12).y[:, -1] for e in ([1, 0], [0, 1])]
        np.abs(np.linalg.eigvals(np.array(cols).T)).max()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pendula", default=str(ROOT / "target" / "release" / "pendula"))
    exe = ap.parse_args().pendula
    # the command line first: a process of this interpreter that has used
    # Symbolica holds its one-instance lock until it exits, and a command line
    # started after that would wait for it
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "c.json")
        cli = [exe, "chart", str(MATHIEU), "--x", "a=-1:6:100", "--y", "q=0:5:100", "--threads", "1", "--out", out]
        rs_chart = best(lambda: subprocess.run(cli, check=True, capture_output=True))
        out2 = os.path.join(tmp, "b.json")
        cli2 = [exe, "continue", str(PENDULUM), "--vary", "q=0.2:30", "--set", "mu=10", "--max-points", "200", "--step", "0.02", "--out", out2]
        # 200 points short of q = 30: exit code 4, the branch written
        rs_branch = best(lambda: subprocess.run(cli2, check=False, capture_output=True))
        with open(out2) as f:
            rs_points = sum(len(b["points"]) for b in json.load(f)["branches"])
    m = pendula.load(MATHIEU)
    p = pendula.load(PENDULUM)
    rows = []
    py_chart = best(lambda: m.chart(x=("a", -1, 6, 100), y=("q", 0, 5, 100), threads=1))
    py_branch = best(lambda: p.continuation(vary=("q", 0.2, 30.0), set={"mu": 10.0}, max_points=200, step=0.02))
    py_points = len(p.continuation(vary=("q", 0.2, 30.0), set={"mu": 10.0}, max_points=200, step=0.02).values)
    assert py_points == rs_points == 200, (py_points, rs_points)
    rng = np.random.default_rng(1)
    sample = list(zip(rng.uniform(-1, 6, 100), rng.uniform(0, 5, 100)))
    sp = best(lambda: scipy_chart(sample), n=1) * 100  # per 10^4 cells
    rows.append(("10^4-cell chart, 1 thread", py_chart, rs_chart, sp))
    rows.append(("backbone branch, 200 points", py_branch, rs_branch, None))
    print(f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; {datetime.date.today()}")
    print("| work | Python (s) | command line (s) | Python / Rust | SciPy (s) | SciPy / Python |")
    print("|---|---|---|---|---|---|")
    for name, a, b, c in rows:
        s = "" if c is None else f"{c:.1f} | {c / a:.0f}x"
        print(f"| {name} | {a:.3f} | {b:.3f} | {a / b:.2f} | {s or ' | '} |")


if __name__ == "__main__":
    main()

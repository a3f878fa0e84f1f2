#!/usr/bin/env python3
"""Check that the peer computed the same thing: pendula's series (the JSON of
`pendula derive --format json`) against SymPy's (sympy_derive.py --json), every
coordinate and order, evaluated at seeded random points.

    python3 check_series.py PENDULA.json SYMPY.json

Exit 1 (and say where) when a coefficient differs.
"""

import json
import random
import re
import sys

import sympy as sp

FUNCTIONS = {"sin", "cos", "tan", "exp", "log", "sqrt"}


def parse(text):
    """Our syntax or SymPy's printout, every name a plain symbol (no `gamma`
    or `beta` functions)."""
    names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", text)) - FUNCTIONS
    return sp.parse_expr(text.replace("^", "**"), local_dict={n: sp.Symbol(n) for n in names})


def main():
    ours = json.load(open(sys.argv[1]))
    theirs = json.load(open(sys.argv[2]))
    rng = random.Random(7)
    checked = 0
    for acc in ours["accelerations"]:
        q = acc["coordinate"]
        mine = {str(s["order"]): parse(s["expr"]) for s in acc["series"]}
        other = {k: parse(v) for k, v in theirs[q].items()}
        for k in sorted(set(mine) | set(other), key=int):
            a, b = mine.get(k, sp.Integer(0)), other.get(k, sp.Integer(0))
            names = sorted({s.name for s in (a.free_symbols | b.free_symbols)})
            for _ in range(3):
                env = {n: rng.uniform(0.6, 1.9) for n in names}
                va = complex(a.subs({sp.Symbol(n): v for n, v in env.items()}).evalf())
                vb = complex(b.subs({sp.Symbol(n): v for n, v in env.items()}).evalf())
                if abs(va - vb) > 1e-9 * (1 + abs(va)):
                    print(f"{q} order {k}: pendula {va} vs SymPy {vb} at {env}")
                    sys.exit(1)
            checked += 1
    print(f"{checked} coefficients agree")


if __name__ == "__main__":
    main()

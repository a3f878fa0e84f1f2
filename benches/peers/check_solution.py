#!/usr/bin/env python3
"""Check that the peer computed the same periodic solution: pendula's (the JSON
of `pendula solve --format json`) against SymPy's (sympy_solve.py --json),
every order and harmonic, evaluated at seeded random parameter values.

    python3 check_solution.py PENDULA.json SYMPY.json

Exit 1 (and say where) when a coefficient differs.
"""

import json
import random
import sys

import sympy as sp

from check_series import parse


def main():
    ours = json.load(open(sys.argv[1]))
    theirs = json.load(open(sys.argv[2]))
    rng = random.Random(11)
    checked = 0
    (sol,) = ours["solutions"]
    for o in sol["orders"]:
        k = str(o["order"])
        mine = {f"{h['kind']} {h['n']}": parse(h["coefficient"]) for h in o["harmonics"]}
        other = {h: parse(c) for h, c in theirs.get(k, {}).items()}
        for h in sorted(set(mine) | set(other)):
            a, b = mine.get(h, sp.Integer(0)), other.get(h, sp.Integer(0))
            names = sorted({s.name for s in (a.free_symbols | b.free_symbols)})
            for _ in range(3):
                # exact rational points: the comparison is exact, even near a resonance
                env = {n: sp.Rational(rng.randint(60, 290), 100) for n in names}
                va = sp.nsimplify(a).subs({sp.Symbol(n): v for n, v in env.items()})
                vb = sp.nsimplify(b).subs({sp.Symbol(n): v for n, v in env.items()})
                if sp.simplify(va - vb) != 0:
                    print(f"order {k} {h}: pendula {va} vs SymPy {vb} at {env}")
                    sys.exit(1)
            checked += 1
    if checked == 0:
        print("no coefficient compared")
        sys.exit(1)
    print(f"{checked} harmonics agree")


if __name__ == "__main__":
    main()

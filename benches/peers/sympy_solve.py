#!/usr/bin/env python3
"""The work of `pendula solve` for model 1 done with plain SymPy, for a side-by-side timing.

Derives the series of model 1 (variant exact) with sympy_derive.py, then
solves the hierarchy for the periodic solution phi = sum_k mu^-k phi_k(tau):
at order k, phi = sum_{j<k} eps^j phi_j + eps^k u, the coefficient of eps^k (expand,
then coeff: sympy.series gave a wrong order-3 coefficient here) of
phi'' - sum_m eps^m a_m(phi, phi', tau) is u'' + Omega^2 u - G_k(tau); G_k is
reduced to harmonics through z = exp(i tau) and each
harmonic divided by Omega^2 - n^2, the coefficient brought to a normal form
with sympy.cancel, as pendula does.

    python3 sympy_solve.py 3 [--json OUT]

Prints the seconds derive + solve took (imports excluded). With --json, writes
{order: {"cos n" | "sin n": "coefficient"}} for the runner to check against
`pendula solve --format json` at sample points.
"""

import json
import sys
import time

import sympy as sp

import sympy_derive


def harmonics(e, tau):
    """{(kind, n): coefficient} of a trigonometric polynomial in tau, through
    z = exp(i tau): cos(n tau) = (z^n + z^-n)/2, sin(n tau) = (z^n - z^-n)/(2i)."""
    z = sp.Symbol("z")

    def power(arg):
        n = sp.diff(arg, tau)
        assert n.is_integer and sp.expand(arg - n * tau) == 0, arg
        return z**n

    e = e.replace(sp.cos, lambda a: (power(a) + 1 / power(a)) / 2)
    e = e.replace(sp.sin, lambda a: (power(a) - 1 / power(a)) / (2 * sp.I))
    e = sp.expand(e)
    by_power = {}
    for term in sp.Add.make_args(e):
        c, n = term.as_coeff_exponent(z)
        by_power[int(n)] = by_power.get(int(n), 0) + c
    out = {}
    for n in sorted({abs(m) for m in by_power}):
        cp, cm = by_power.get(n, 0), by_power.get(-n, 0)
        if n == 0:
            cos = cp
            sin = 0
        else:
            cos, sin = cp + cm, sp.I * (cp - cm)
        for kind, c in (("cos", cos), ("sin", sin)):
            c = sp.expand(c)
            if c != 0:
                out[(kind, n)] = c
    return out


def solve(series, order):
    tau, eps, u, ut = sp.symbols("tau eps u u_t")
    Omega = sp.Symbol("Omega", positive=True)
    phi, phit = sp.symbols("phi phi_t")
    rhs = sum(eps**k * c for k, c in series["phi"].items())
    # the operator: phi'' + Omega^2 phi (a_0 = -Omega^2 phi + sin(tau) for this model)
    solved = []
    for k in range(order + 1):
        known = sum(eps**j * s for j, s in enumerate(solved))
        trial = known + eps**k * u
        trial_t = sp.diff(known, tau) + eps**k * ut
        f = rhs.subs({phi: trial, phit: trial_t}, simultaneous=True)
        # coefficient of eps^k, with u and u' set to zero once the operator is split off
        fk = sp.expand(f).coeff(eps, k)
        # u'' = -Omega^2 u + g  =>  u'' + Omega^2 u = g
        g = sp.expand(fk.subs({u: 0, ut: 0}))
        sol = 0
        for (kind, n), c in sorted(harmonics(g, tau).items()):
            coef = sp.cancel(c / (Omega**2 - n**2))
            sol += coef * (sp.cos(n * tau) if kind == "cos" else sp.sin(n * tau))
        solved.append(sol)
    return solved, tau


def main():
    order = int(sys.argv[1])
    start = time.perf_counter()
    series = sympy_derive.derive(sympy_derive.model1(), order, "cramer")
    solved, tau = solve(series, order)
    seconds = time.perf_counter() - start
    print(f"{seconds:.6f}")
    if "--json" in sys.argv:
        path = sys.argv[sys.argv.index("--json") + 1]
        out = {}
        for k, s in enumerate(solved):
            out[str(k)] = {f"{kind} {n}": str(c) for (kind, n), c in harmonics(s, tau).items()}
        with open(path, "w") as fh:
            json.dump(out, fh)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The work of `pendula derive` done with plain SymPy, for a side-by-side timing.

For model 1 (elliptic pendulum) or model 2 (rigid body on a spring), from the
body positions of the model files: T, V, L -> Euler-Lagrange equations ->
mass matrix and forcing -> the scaling of the model file -> accelerations
(M^-1 f) -> series in 1/mu through order N -> each coefficient brought to a
rational-function normal form (sympy.cancel), as pendula does.

    python3 sympy_derive.py model1 3 [--json OUT] [--method cramer|lusolve]
    python3 sympy_derive.py model2 2 [--json OUT] [--method cramer|lusolve]

Prints the seconds the derivation took (imports excluded). With --json, writes
the series coefficients {coordinate: {order: "expr"}} in the scaled symbols,
so that the runner can check them against pendula's at a sample point.
"""

import json
import sys
import time

import sympy as sp


def euler_lagrange(L, qs, t):
    """d/dt dL/dq' - dL/dq for every coordinate (qs are functions of t)."""
    return [sp.diff(sp.diff(L, sp.diff(q, t)), t) - sp.diff(L, q) for q in qs]


def model1():
    t = sp.Symbol("t")
    M, ell, a, b, g, omega = sp.symbols("M ell a b g omega", positive=True)
    Phi = sp.Function("Phi")(t)
    x = a * sp.cos(omega * t) + ell * sp.cos(Phi)
    y = b * sp.sin(omega * t) + ell * sp.sin(Phi)
    T = M * (sp.diff(x, t) ** 2 + sp.diff(y, t) ** 2) / 2
    V = -M * g * x
    # scaling: tau = omega t, Phi = phi/mu, g = Omega^2 ell omega^2, a = nu b, b = ell/mu
    Omega, nu, mu = sp.symbols("Omega nu mu", positive=True)
    subs = {g: Omega**2 * ell * omega**2, a: nu * b}
    subs_b = {b: ell / mu}
    return dict(
        t=t, L=T - V, qs=[Phi], names=["phi"], scale=[1 / mu], omega=omega,
        subs=[subs, subs_b], mu=mu, drop=[M, ell, omega],
    )


def model2():
    t = sp.Symbol("t")
    M, J, h, d, l, K, a, b, g, omega = sp.symbols("M J h d l K a b g omega", positive=True)
    beta, theta, phi = (sp.Function(n)(t) for n in ("beta", "theta", "phi"))
    x = a * sp.cos(omega * t) + (d + beta) * sp.sin(theta) + h * sp.sin(phi)
    y = b * sp.sin(omega * t) + (d + beta) * sp.cos(theta) + h * sp.cos(phi)
    T = M * (sp.diff(x, t) ** 2 + sp.diff(y, t) ** 2) / 2 + J * sp.diff(phi, t) ** 2 / 2
    V = -M * g * y + K * (d + beta - l) ** 2 / 2
    G, omega_n, gamma, sigma, mu = sp.symbols("G omega_n gamma sigma mu", positive=True)
    # the substitutions of the model file, applied until none is left
    s1 = {K: omega_n**2 * M * omega**2, g: G * omega**2}
    s2 = {l: d - M * (g + gamma * omega**2) / K, J: M * h * (G + gamma) / sigma**2}
    s3 = {d: mu * h}
    return dict(
        t=t, L=T - V, qs=[beta, theta, phi], names=["beta", "Theta", "Phi"],
        scale=[1, 1 / mu, 1 / mu], omega=omega, subs=[s2, s1, s3], mu=mu, drop=[M, omega],
    )


def derive(spec, order, method):
    t, qs, omega, mu = spec["t"], spec["qs"], spec["omega"], spec["mu"]
    E = euler_lagrange(spec["L"], qs, t)
    acc = [sp.diff(q, t, 2) for q in qs]
    n = len(qs)
    Mm = sp.Matrix(n, n, lambda i, j: sp.expand(sp.diff(E[i], acc[j])))
    f = sp.Matrix([-sp.expand(E[i].subs({a: 0 for a in acc})) for i in range(n)])
    # the scaled variables: tau = omega t, q_i = c_i Q_i(tau)
    tau, eps = sp.symbols("tau eps")
    Q = [sp.Symbol(nm) for nm in spec["names"]]
    Qt = [sp.Symbol(nm + "_t") for nm in spec["names"]]
    # velocities first (q' = c omega Q_t), then coordinates, then time
    to_scaled = {}
    for q, c, Qi, Qti in zip(qs, spec["scale"], Q, Qt):
        to_scaled[sp.diff(q, t)] = c * omega * Qti
    def scaled(e):
        e = e.subs(to_scaled)
        e = e.subs({q: c * Qi for q, c, Qi in zip(qs, spec["scale"], Q)})
        e = e.subs(t, tau / omega)
        for s in spec["subs"]:
            e = e.subs(s)
        return e
    Ms = Mm.applyfunc(scaled)
    fs = f.applyfunc(scaled)
    out = {}
    if method == "lusolve":
        # the direct route: solve, then expand (did not finish in 12 CPU minutes for model 2)
        qdd = Ms.LUsolve(fs)
        series = [
            sp.series(sp.expand(qdd[i] / (spec["scale"][i] * omega**2)).subs(mu, 1 / eps), eps, 0, order + 1)
            for i in range(n)
        ]
    else:
        # the route of `pendula derive`: Cramer's rule, q''_i = det(M_i)/det(M), on the
        # entries expanded in eps = 1/mu first (generously, so that no order <= N is lost)
        depth = order + 6
        def trunc(e):
            return sp.series(sp.expand(e).subs(mu, 1 / eps), eps, 0, depth).removeO()
        Me = Ms.applyfunc(trunc)
        fe = fs.applyfunc(trunc)
        det = sp.expand(Me.det(method="berkowitz"))
        series = []
        for i in range(n):
            Mi = Me.copy()
            Mi[:, i] = fe
            num = sp.expand(Mi.det(method="berkowitz"))
            # accelerations in the scaled coordinates: Q'' = q'' / (c omega^2)
            c = (spec["scale"][i] * omega**2).subs(mu, 1 / eps)
            series.append(sp.series(num / (det * c), eps, 0, order + 1))
    for i, nm in enumerate(spec["names"]):
        ser = sp.expand(series[i].removeO())
        coeffs = {}
        for k in range(-2, order + 1):
            c = sp.cancel(ser.coeff(eps, k))
            if c != 0:
                coeffs[k] = c
        out[nm] = coeffs
    return out


def main():
    which, order = sys.argv[1], int(sys.argv[2])
    spec = {"model1": model1, "model2": model2}[which]()
    start = time.perf_counter()
    method = sys.argv[sys.argv.index("--method") + 1] if "--method" in sys.argv else "cramer"
    series = derive(spec, order, method)
    seconds = time.perf_counter() - start
    print(f"{seconds:.6f}")
    if "--json" in sys.argv:
        path = sys.argv[sys.argv.index("--json") + 1]
        with open(path, "w") as fh:
            json.dump({q: {str(k): str(v) for k, v in c.items()} for q, c in series.items()}, fh)


if __name__ == "__main__":
    main()

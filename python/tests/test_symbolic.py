"""Derivations and closed forms against independent computations: SymPy's
own Euler–Lagrange equations, the first orders of the elliptic pendulum's
series by hand, the pendulum's exact period."""

from __future__ import annotations

import json

import numpy as np
import pytest
import sympy as sp
from scipy.special import ellipk

import pendula
from conftest import ROOT, model_path


def sympy_euler_lagrange(q_names, positions, masses, gravity_axis, g):
    """d/dt ∂L/∂q̇ − ∂L/∂q for point masses under gravity along +axis, in
    the names pendula prints (q, q_t, q_tt)."""
    t = sp.Symbol("t")
    qf = [sp.Function(n)(t) for n in q_names]
    subs_f = dict(zip([sp.Symbol(n) for n in q_names], qf))
    T = V = 0
    for m, r in zip(masses, positions):
        r = [sp.sympify(c).subs(subs_f) for c in r]
        v = [sp.diff(c, t) for c in r]
        T += sp.Rational(1, 2) * m * sum(c**2 for c in v)
        V += -m * g * r[gravity_axis]
    L = T - V
    out = []
    for n, q in zip(q_names, qf):
        e = sp.diff(sp.diff(L, sp.diff(q, t)), t) - sp.diff(L, q)
        back = {}
        for k, qq in zip(q_names, qf):
            back[sp.diff(qq, t, 2)] = sp.Symbol(k + "_tt")
            back[sp.diff(qq, t)] = sp.Symbol(k + "_t")
        e = e.subs(back)
        e = e.subs({qq: sp.Symbol(k) for k, qq in zip(q_names, qf)})
        out.append(sp.expand(e))
    return out


def test_simple_pendulum_equation_is_sympys_euler_lagrange():
    m, l, g = sp.symbols("m l g")
    d = pendula.load(model_path("simple_pendulum")).derive(order=2)
    want = sympy_euler_lagrange(["theta"], [("l*cos(theta)", "l*sin(theta)")], [m], 0, g)
    assert sp.simplify(sp.sympify(d.equations[0]) - want[0]) == 0
    # and the printed series: q'' = -q + q^3/(6 mu^2)
    assert [(k, str(e)) for k, e in d.series["q"]] == [(0, "-q"), (2, "1/6*q^3")]


def test_double_pendulum_equations_are_sympys_euler_lagrange():
    m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g")
    d = pendula.load(model_path("double_pendulum")).derive(order=1)
    pos = [
        ("l1*cos(theta1)", "l1*sin(theta1)"),
        ("l1*cos(theta1) + l2*cos(theta2)", "l1*sin(theta1) + l2*sin(theta2)"),
    ]
    want = sympy_euler_lagrange(["theta1", "theta2"], pos, [m1, m2], 0, g)
    for got, w in zip(d.equations, want):
        assert sp.simplify(sp.expand_trig(sp.sympify(got) - w)) == 0


def test_sympify_of_an_expression_is_sympys_parse_of_its_text():
    d = pendula.load(model_path("double_pendulum")).derive(order=1)
    for e in d.equations + list(d.accelerations.values()):
        assert sp.sympify(e) == sp.parse_expr(str(e).replace("^", "**"))
        assert e._repr_latex_().startswith("$") and "\\" in e.latex


def test_elliptic_pendulum_first_orders_and_resonances():
    # eq. (6)-(8): phi_0 = sin(tau)/(Omega^2 - 1), phi_1 = -nu sin(2 tau)/(2 (Omega^2-1)(Omega^2-4))
    s = pendula.load(model_path("elliptic_pendulum")).solve(order=2)
    Om, nu, tau = sp.symbols("Omega nu tau")
    phi0 = sp.sin(tau) / (Om**2 - 1)
    phi1 = -nu * sp.sin(2 * tau) / (2 * (Om**2 - 1) * (Om**2 - 4))
    assert sp.simplify(sp.sympify(s.orders["phi"][0]) - phi0) == 0
    assert sp.simplify(sp.sympify(s.orders["phi"][1]) - phi1) == 0
    named = {(r.harmonic, sp.factor(sp.sympify(r.denominator))) for r in s.resonances}
    assert (1, sp.factor(Om**2 - 1)) in named and (2, sp.factor(Om**2 - 4)) in named
    # evaluated on an array: the sum of the orders, derivative by SymPy
    at = {"Omega": 2.5, "nu": 0.8, "mu": 50.0}
    taus = np.linspace(0, 2 * np.pi, 7)
    y = s(taus, **at)
    total = sum(sp.sympify(o) * sp.Symbol("mu") ** -k for k, o in enumerate(s.orders["phi"]))
    f = sp.lambdify(tau, total.subs(at), "numpy")
    df = sp.lambdify(tau, sp.diff(total, tau).subs(at), "numpy")
    assert y.shape == (2, 7)
    np.testing.assert_allclose(y[0], f(taus), rtol=0, atol=1e-13)
    np.testing.assert_allclose(y[1], df(taus), rtol=0, atol=1e-13)
    assert s(0.5, **at).shape == (2,)


def test_resonant_values_raise_solve_error_naming_the_denominator():
    s = pendula.load(model_path("elliptic_pendulum")).solve(order=1)
    with pytest.raises(pendula.SolveError, match="Omega"):
        s(np.zeros(1), Omega=1.0, nu=0.5, mu=10.0)


def test_lindstedt_frequency_is_the_exact_pendulums():
    # q = mu theta; A the turning point: omega = pi / (2 K(sin^2(theta0/2)))
    s = pendula.load(model_path("simple_pendulum")).lindstedt("q", "A", order=4, convention="initial")
    mu, a = 10.0, 3.0
    doc = json.loads(s.to_json(set={"A": a, "mu": mu}))
    theta0 = a / mu
    exact = np.pi / (2 * ellipk(np.sin(theta0 / 2) ** 2))
    assert abs(doc["values"]["frequency"] - exact) < 2e-7, (doc["values"]["frequency"], exact)
    # the series of the exact period's 2 pi (1 + theta0^2/16 + 11 theta0^4/3072): 1 - theta0^2/16 + theta0^4/3072
    w = [sp.sympify(e) for e in s.frequency]
    A, MU = sp.symbols("A mu")
    series = sum(c * MU**-k for k, c in enumerate(w))
    th = sp.Symbol("th")
    got = sp.series(series.subs(A, th * MU), MU, sp.oo, 5).removeO()
    assert sp.simplify(got - (1 - th**2 / 16 + th**4 / 3072)) == 0
    # the state at theta: q(0) = A
    y = s(0.0, A=a, mu=mu)
    assert abs(y[0] - a) < 1e-12 and abs(y[1]) < 1e-12


def test_check_passes_on_the_pendulum_and_names_a_wrong_check():
    ok = pendula.load(model_path("simple_pendulum")).check()
    assert ok.passed and ok.failure is None and ok.text
    bad = pendula.load(str(ROOT / "tests" / "bad_input" / "38_wrong_check.toml")).check()
    assert not bad.passed
    assert "38_wrong_check.toml:27:17: checks[0].acceleration" in bad.failure


def test_the_weak_duffing_slow_flows_backbone_is_the_published_one():
    # X'' + Omega^2 X = mu^-2 (f cos tau - delta X' - beta3 X^3), Omega = 1 + sigma mu^-2:
    # the free frequency Omega + 3 beta3 a^2/8 mu^-2 (Duffing's backbone to first order in
    # the amplitude squared, the textbook result) meets the forcing's, 1, where
    # sigma = -3 beta3 a^2 / 8
    flow = pendula.load(model_path("damped_duffing")).resonance("Omega = 1 + sigma*mu^-2", variant="weak")
    backbone = sp.sympify(flow.document["backbone"].replace("^", "**"))
    beta3 = sp.Symbol("beta3")
    (a,) = backbone.free_symbols - {beta3}
    assert sp.simplify(backbone + 3 * beta3 * a**2 / 8) == 0
    assert "\\" in flow.latex() and flow.to_json().startswith("{")


def test_the_weak_duffings_second_order_backbone_is_the_textbook_series():
    # the free Duffing x'' + x + b x^3 = 0 by Lindstedt, the classical series: with the turning
    # point A, omega = 1 + 3bA^2/8 - 21 b^2 A^4/256; in tune with the forcing at
    # Omega omega(A; beta3/Omega^2) = 1, Omega = 1 + sigma/mu^2 (b = beta3/mu^2):
    # sigma = -3 beta3 A^2/8 - (9/64 - 21/256) beta3^2 A^4/mu^2
    m = pendula.load(model_path("damped_duffing"))
    flow = m.resonance("Omega = 1 + sigma*mu^-2", variant="weak", order=2, convention="initial")
    assert flow.order == 2 and flow.document["second_order"]["convention"] == "initial"
    backbone = sp.sympify(flow.document["second_order"]["backbone"].replace("^", "**"))
    beta3, mu, a = sp.symbols("beta3 mu a")
    want = -3 * beta3 * a**2 / 8 - (sp.Rational(9, 64) - sp.Rational(21, 256)) * beta3**2 * a**4 / mu**2
    assert sp.simplify(backbone - want) == 0
    assert m.resonance("Omega = 1 + sigma*mu^-2", variant="weak").order == 1
    with pytest.raises(ValueError, match="^order: 3: the slow flow is built to order 1 or 2"):
        m.resonance("Omega = 1 + sigma*mu^-2", variant="weak", order=3)
    with pytest.raises(ValueError, match="^convention: the first-order slow flow has one amplitude"):
        m.resonance("Omega = 1 + sigma*mu^-2", variant="weak", convention="initial")


def test_the_swinging_springs_coupled_flow_is_the_hand_derived_2_to_1_flow():
    # x'' + x = mu^-1 (q'^2 - q^2/8), q'' + q/4 = mu^-1 (x q/4 - 2 x' q' - 9 sigma q/16) at
    # lam = 1/3 + sigma/mu; averaged by hand (tests/pipeline/coupled_scales.rs):
    # a1' = -3/8 a1 a2 sin g, a1 beta1' = -3/8 a1 a2 cos g - 9/16 sigma a1,
    # a2' = 3/32 a1^2 sin g, a2 beta2' = -3/32 a1^2 cos g, g = 2 beta1 - beta2
    flow = pendula.load(model_path("elastic_pendulum")).resonance(
        ["lam = 1/3 + sigma*mu^-1"], variant="swinging"
    )
    assert isinstance(flow, pendula.CoupledSlowFlow)
    assert flow.frequencies == ["1/2", "1"]
    assert flow.resonances == ["w2 = 2*w1"]
    a1, a2, b1, b2, sigma = sp.symbols("a1 a2 beta1 beta2 sigma")
    g = 2 * b1 - b2
    want = {
        "da1/dT": -sp.Rational(3, 8) * a1 * a2 * sp.sin(g),
        "a1*dbeta1/dT": -sp.Rational(3, 8) * a1 * a2 * sp.cos(g) - sp.Rational(9, 16) * sigma * a1,
        "da2/dT": sp.Rational(3, 32) * a1**2 * sp.sin(g),
        "a2*dbeta2/dT": -sp.Rational(3, 32) * a1**2 * sp.cos(g),
    }
    got = flow.polar
    assert set(got) == set(want)
    for name, w in want.items():
        assert sp.simplify(sp.sympify(got[name]) - w) == 0, name
    (invariant,) = flow.invariants
    assert sp.expand(sp.sympify(invariant) - (a1**2 + 4 * a2**2)) == 0
    assert flow.latex().count("\\frac") >= 4 and flow.document["method"] == "multiple_scales_coupled"


def test_coupled_declarations_are_checked():
    m = pendula.load(model_path("quadratic_pair"))
    with pytest.raises(ValueError, match="^resonance: 'w2' is detuned twice"):
        m.resonance(["w2 = 1 + s2*mu^-1", "w2 = 1 + s3*mu^-1"])
    with pytest.raises(pendula.SolveError, match="K\\[1\\]\\[1\\] = -w1\\^2 is not a number"):
        m.resonance("w2 = 1 + s2*mu^-1")
    with pytest.raises(TypeError, match="^resonance:"):
        m.resonance([1])  # type: ignore[list-item]


def test_double_pendulum_modes_are_sympys_generalized_eigenvalues():
    """pendula's closed-form ω² at the hanging rest against SymPy's own
    linearization (the Hessians of T and V at rest) and numpy's eigenvalues of
    M⁻¹K, at numbers; the mode shapes solve (K − λM) A = 0."""
    m = pendula.load(model_path("double_pendulum")).modes()
    hanging = m.equilibria[0]
    assert [p["label"] for p in hanging["position"]] == ["0", "0"]
    names = sp.symbols("m1 m2 l1 l2 g", positive=True)
    m1, m2, l1, l2, g = names
    a, b, da, db = sp.symbols("a b da db")
    T = sp.Rational(1, 2) * (m1 + m2) * l1**2 * da**2 + m2 * l1 * l2 * sp.cos(a - b) * da * db + sp.Rational(1, 2) * m2 * l2**2 * db**2
    V = -(m1 + m2) * g * l1 * sp.cos(a) - m2 * g * l2 * sp.cos(b)
    rest = {a: 0, b: 0, da: 0, db: 0}
    M = sp.hessian(T, (da, db)).subs(rest)
    K = sp.hessian(V, (a, b)).subs(rest)
    values = {m1: 1.3, m2: 0.7, l1: 0.9, l2: 1.6, g: 9.81}
    Mn = np.array(M.subs(values), dtype=float)
    Kn = np.array(K.subs(values), dtype=float)
    want = np.sort(np.linalg.eigvals(np.linalg.solve(Mn, Kn)).real)
    lam = sp.Symbol(hanging["variable"])
    got = []
    for mode in hanging["modes"]:
        root = float(sp.sympify(mode["root"].replace("^", "**"), locals={str(s): s for s in names}).subs(values))
        shape = [float(sp.sympify(x.replace("^", "**"), locals={str(s): s for s in names}).subs(values)) for x in mode["shape"]]
        residual = (Kn - root * Mn) @ np.array(shape)
        assert np.max(np.abs(residual)) < 1e-10 * np.max(np.abs(Kn))
        got.append(root)
    assert np.allclose(np.sort(got), want, rtol=1e-12, atol=0)
    assert lam.name == "lambda"
    assert "det(K - lambda M)" in m.text()
    shown = m._repr_latex_()
    assert shown.startswith("$$\\begin{gathered}") and "\\lambda" in shown and "\\section" not in shown

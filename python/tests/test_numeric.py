"""Orbits, trajectories, charts and branches against SciPy: solve_ivp
trajectories and monodromy matrices, the pendulum's exact period (elliptic
integrals), Mathieu's characteristic values."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import ellipk, mathieu_a, mathieu_b

import pendula
from conftest import model_path


def pendulum_period(theta0: float) -> float:
    return 4 * ellipk(np.sin(theta0 / 2) ** 2)


def test_simulate_is_scipys_trajectory():
    mu = 5.0
    r = pendula.load(model_path("simple_pendulum")).simulate(set={"mu": mu}, initial=[2.0, 0.0], t_end=10.0, samples=50)
    assert r.state == ["q", "q_t"] and r.y.shape == (51, 2)
    ref = solve_ivp(lambda t, y: [y[1], -mu * np.sin(y[0] / mu)], (0, 10), [2.0, 0.0], t_eval=r.t, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(r.y.T, ref.y, atol=1e-8)


def test_stability_period_is_the_exact_pendulums():
    mu = 10.0
    o = pendula.load(model_path("simple_pendulum")).stability(set={"mu": mu}, amplitude=("q", 8.0))
    assert abs(o.period - pendulum_period(0.8)) < 1e-8 * o.period
    assert abs(o.state[0] - 8.0) < 1e-9


def test_mathieu_multipliers_are_scipys_monodromy_eigenvalues():
    a, q = 0.4, 0.2
    o = pendula.load(model_path("mathieu")).stability(set={"a": a, "q": q})
    f = lambda t, y: [y[1], -(a - 2 * q * np.cos(2 * t)) * y[0]]  # noqa: E731
    cols = [solve_ivp(f, (0, np.pi), e, rtol=1e-12, atol=1e-12).y[:, -1] for e in ([1, 0], [0, 1])]
    want = np.sort_complex(np.linalg.eigvals(np.array(cols).T))
    np.testing.assert_allclose(np.sort_complex(o.multipliers), want, atol=1e-8)
    assert o.stable and o.verdict == "stable"


def test_mathieu_chart_classes_follow_the_characteristic_values():
    q = 0.5
    lo, hi = mathieu_b(1, q), mathieu_a(1, q)  # the first tongue: b1 < a < a1 unstable
    calls = []
    c = pendula.load(model_path("mathieu")).chart(x=("a", 0.2, 1.8, 33), set={"q": q}, threads=2, progress=lambda d, t: calls.append((d, t)))
    assert c.cls.shape == (1, 33) and c.max_modulus.shape == (1, 33)
    checked = 0
    for a, k, rho in zip(c.x, c.cls[0], c.max_modulus[0]):
        if min(abs(a - lo), abs(a - hi)) < 0.02:
            continue
        want = 1 if lo < a < hi else 0
        assert k == want, (a, k, rho, lo, hi)
        checked += 1
    assert checked >= 25
    assert calls and calls[-1] == (33, 33)


def test_backbone_continuation_periods_are_the_exact_pendulums():
    mu = 10.0
    b = pendula.load(model_path("simple_pendulum")).continuation(vary=("q", 2.0, 15.0), set={"mu": mu})
    assert b.complete and len(b.values) > 5
    for v, t in zip(b.values, b.periods):
        assert abs(t - pendulum_period(v / mu)) < 1e-7 * t, (v, t)
    assert abs(b.values[-1] - 15.0) < 1e-9


def test_weak_duffing_response_top_and_folds():
    r = pendula.load(model_path("damped_duffing")).response(
        "Omega = 1 + sigma*mu^-2", vary=("sigma", -1.0, 1.0), set={"delta": 0.1, "beta3": 1.0, "f": 0.1}, variant="weak"
    )
    # delta a = f at the top: a = f/delta = 1
    top = max(p[:, 1].max() for p in r.pieces)
    assert abs(top - 1.0) < 2e-3
    assert len(r.folds) == 2


def test_the_branch_switched_to_at_the_driven_pendulums_branch_point_breaks_its_symmetry():
    # theta'' + delta theta' + Omega^2 sin theta = f cos tau is symmetric under
    # S: (theta, tau) -> (-theta, tau + pi); the branch from rest is of S-symmetric
    # orbits (y(pi) = -y(0)), the one crossing it at its first branch point is not
    om, de = 2.0, 0.2
    b = pendula.load(model_path("damped_driven_pendulum")).continuation(
        vary=("f", 0.5, 8), set={"Omega": om, "delta": de, "mu": 1}, initial="zero", max_points=60, switch="BP"
    )
    bp = [v for t, v in b.tagged if t == "BP"]
    assert bp and b.switched is not None

    def flow(f, y0, t):
        rhs = lambda s, y: [y[1], -de * y[1] - om**2 * np.sin(y[0]) + f * np.cos(s)]  # noqa: E731
        return solve_ivp(rhs, (0, t), y0, rtol=1e-11, atol=1e-12).y[:, -1]

    for f, y0 in [(b.values[3], b.states[3]), (b.values[-1], b.states[-1])]:
        np.testing.assert_allclose(flow(f, y0, np.pi), -y0, atol=1e-6)
    s = b.switched
    k = len(s.values) // 2
    f, y0 = s.values[k], s.states[k]
    np.testing.assert_allclose(flow(f, y0, 2 * np.pi), y0, atol=1e-6)  # periodic
    assert np.abs(flow(f, y0, np.pi) + y0).max() > 1e-2  # not S-symmetric


def test_coupled_response_finds_every_textbook_fixed_point_of_the_quadratic_pair():
    # Nayfeh & Mook 6.5: single-mode a2 = (f/2)/sqrt(d2^2 + s2^2); coupled a2 = G = sqrt(d1^2 + s1^2)/c
    # with a1^2 = 4 G p for each positive root p of
    # (d1^2 + s1^2) p^2 + 2 G (d1 d2 - s1 s2) p + G^2 (d2^2 + s2^2) - f^2/4 = 0 (a pair +-(X1, Y1) each)
    c, d1, d2, s1, f = 1.0, 0.1, 0.1, 0.2, 0.3
    m = pendula.load(model_path("quadratic_pair"))
    r = m.response(
        ["w2 = 1 + s2*mu^-1", "w1 = 1/2 + s1*mu^-1"],
        ("s2", -1.0, 1.0),
        set={"c": c, "d1": d1, "d2": d2, "s1": s1, "f": f},
        points=21,
    )
    assert isinstance(r, pendula.SteadyStates)
    g = np.hypot(d1, s1) / c
    for s2 in np.unique(r.detuning):
        roots = [p for p in np.roots([d1**2 + s1**2, 2 * g * (d1 * d2 - s1 * s2), g**2 * (d2**2 + s2**2) - f**2 / 4])
                 if abs(p.imag) < 1e-12 and p.real > 0]
        here = r.detuning == s2
        assert here.sum() == 1 + 2 * len(roots), s2
        for a, kind in zip(r.amplitudes[here], np.array(r.kind)[here]):
            if kind == "mode 2":
                assert a[0] == 0 or a[0] < 1e-12
                assert abs(a[1] - f / 2 / np.hypot(d2, s2)) < 1e-9
            else:
                assert kind == "coupled" and abs(a[1] - g) < 1e-9
                assert min(abs(a[0] ** 2 - 4 * g * p.real) for p in roots) < 1e-8
    assert any(kind == "pitchfork" for _, kind, _ in r.events)
    assert json.loads(r.to_json())["method"] == "homotopy"
    with pytest.raises(ValueError, match="^vary: 'c' is not a detuning"):
        m.response(["w2 = 1 + s2*mu^-1", "w1 = 1/2 + s1*mu^-1"], ("c", 0.0, 1.0), set={"s2": 0.0})


def test_the_cycle_born_at_the_supercritical_hopf_point_has_the_amplitude_its_lyapunov_coefficient_predicts():
    # x'' - (mu + a x - x^2) x' + x - b x^2 = 0 at a = b = 0: rest loses stability at mu = 0;
    # the normal form |z|^2 = -alpha(mu) / (l1 omega), x = 2 Re(z q1) with |q| = 1, predicts
    # the amplitude of the cycle, here compared with scipy's integration onto it
    m = pendula.load(model_path("self_excited"))
    e = m.equilibria(vary=("mu", -0.2, 0.2), set={"a": 0, "b": 0})
    assert e.complete
    [(at, omega, l1, kind)] = e.hopf
    assert abs(at) < 1e-9 and kind == "supercritical"
    # alpha'(0) from the eigenvalues of the branch (Re of the pair against mu)
    re = np.array([ev[0].real for ev in e.eigenvalues])
    slope = np.polyfit(e.values, re, 1)[0]
    mu = 0.01
    z2 = -slope * mu / (l1 * omega)
    # q = (1, i omega)/|.|: x = 2 Re(z q1), amplitude 2|z|/sqrt(1 + omega^2)
    predicted = 2 * np.sqrt(z2) / np.sqrt(1 + omega**2)
    rhs = lambda t, y: [y[1], (mu - y[0] ** 2) * y[1] - y[0]]  # noqa: E731
    s = solve_ivp(rhs, (0, 3000), [0.05, 0], rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(2900, 3000, 20001)
    amplitude = np.abs(s.sol(t)[0]).max()
    assert abs(amplitude - predicted) < 0.01 * predicted, (amplitude, predicted)


def test_the_bead_on_a_hoop_eigenvalues_are_numpys_of_the_jacobian():
    g, r = 9.81, 0.4
    m = pendula.load(model_path("bead_on_hoop"))
    e = m.equilibria(vary=("omega", 2.0, 8.0), set={"m": 1, "g": g, "r": r}, switch="BP")
    [bp] = [v for t, v in e.tagged if t == "BP"]
    assert abs(bp - np.sqrt(g / r)) < 1e-8
    assert e.switched is not None and len(e.switched.values) > 5
    for w, (theta,), ev in zip(e.switched.values, e.switched.coordinates, e.switched.eigenvalues):
        # theta'' = sin(theta) (omega^2 cos(theta) - g/r): the Jacobian by central differences
        f = lambda th: np.sin(th) * (w**2 * np.cos(th) - g / r)  # noqa: E731
        h = 1e-6
        jac = np.array([[0, 1], [(f(theta + h) - f(theta - h)) / (2 * h), 0]])
        expected = sorted(np.linalg.eigvals(jac).astype(complex), key=lambda z: (-z.real, -z.imag))
        np.testing.assert_allclose(ev, expected, atol=1e-6)
        assert abs(np.cos(theta) - g / (r * w * w)) < 1e-9


def test_the_cycles_from_the_hopf_point_are_scipys_limit_cycles():
    # switch="Hopf": the branch of cycles set out from the Hopf point; at each
    # of three of its points, SciPy integrates one period from the cycle's start
    m = pendula.load(model_path("self_excited"))
    e = m.equilibria(vary=("mu", -0.1, 0.1), set={"a": 0.5, "b": -1}, switch="Hopf")
    c = e.cycles
    assert c is not None and c.complete and len(c.values) > 5
    for k in (0, len(c.values) // 2, -1):
        mu, y0, t = c.values[k], c.states[k], c.periods[k]
        rhs = lambda s, y: [y[1], (mu + 0.5 * y[0] - y[0] ** 2) * y[1] - y[0] - y[0] ** 2]  # noqa: E731
        end = solve_ivp(rhs, (0, t), y0, rtol=1e-11, atol=1e-12).y[:, -1]
        np.testing.assert_allclose(end, y0, atol=1e-6)
        assert np.abs(y0).max() > 1e-3  # a cycle, not the rest


def test_the_closed_form_lyapunov_coefficient_of_modes_is_the_continuations():
    # x'' - eps (mu + x^2 - x^4) x' + x = 0: modes solves D = -eps mu = 0 for mu and
    # gives l1 = eps/4 exactly; the continuation computes it numerically at its Hopf point
    m = pendula.load(model_path("subcritical_oscillator"))
    closed = m.modes(set={"eps": 0.2}).equilibria[0]["hopf"]
    assert closed["solved_for"] == "mu" and closed["solved_value"] == "0"
    e = m.equilibria(vary=("mu", -0.3, 0.3), set={"eps": 0.2})
    [(at, omega, l1, kind)] = e.hopf
    # located where the pair's real part -eps mu / 2 changes sign, to the locator's 1e-7
    assert abs(at) < 1e-7 and abs(omega - 1) < 1e-9
    assert abs(closed["lyapunov_value"] - 0.2 / 4) < 1e-15
    assert abs(l1 - closed["lyapunov_value"]) < 1e-7
    assert kind == closed["criticality"] == "subcritical"


def test_zieglers_damped_column_loses_stability_where_numpys_eigenvalues_cross_the_axis():
    # the upright column's linearization written out (M, C, K of the model file's
    # comment), its eigenvalues by numpy on either side of the Hopf point the
    # continuation locates
    m = pendula.load(model_path("ziegler"))
    c = 0.05
    e = m.equilibria(vary=("P", 0.0, 3.0), set={"m": 1, "l": 1, "k": 1, "c": c})
    [(at, omega, _, _)] = e.hopf
    mass = np.array([[3.0, 1.0], [1.0, 1.0]])
    damping = c * np.array([[2.0, -1.0], [-1.0, 1.0]])

    def largest(p: float) -> complex:
        stiffness = np.array([[2.0 - p, -1.0 + p], [-1.0, 1.0]])
        a = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)]])
        return max(np.linalg.eigvals(a), key=lambda z: z.real)

    assert largest(at - 1e-6).real < 0 < largest(at + 1e-6).real
    assert abs(abs(largest(at).imag) - omega) < 1e-7
    assert 1.4 < at < 1.5  # below the undamped column's 3.5 - sqrt(2) = 2.086


def test_the_double_pendulums_modes_are_drawn_along_landaus_shapes():
    # the hanging equilibrium's two modes drawn: the rods' angles read back from the
    # displaced chain are a multiple of the shape, whose ratio is Landau's
    # (m1 + m2)(g - lambda l1)/(lambda m2 l2); the largest displacement is 15 % of the size
    m1, m2, l1, l2, g = 1.3, 0.7, 0.9, 1.6, 9.81
    modes = pendula.load(model_path("double_pendulum")).modes(set={"m1": m1, "m2": m2, "l1": l1, "l2": l2, "g": g})
    hanging = [d for d in modes.drawings if d.equilibrium == 0]
    assert len(hanging) == 2
    for d in hanging:
        lam = d.frequency_squared
        _, bob1, bob2 = d.plus
        # gravity along +x of the model is down the picture: a rod's angle from the downward vertical
        t1 = np.arctan2(bob1[0], -bob1[1])
        t2 = np.arctan2(bob2[0] - bob1[0], -(bob2[1] - bob1[1]))
        assert abs(t2 / t1 - (m1 + m2) * (g - lam * l1) / (lam * m2 * l2)) < 1e-9
        np.testing.assert_allclose(d.rest, [[0, 0], [0, -l1], [0, -l1 - l2]], atol=1e-12)
        moved = np.linalg.norm(d.plus - d.rest, axis=1).max()
        assert abs(moved - 0.15 * (l1 + l2)) < 1e-9
        np.testing.assert_allclose(d.minus[1:, 0], -d.plus[1:, 0], atol=1e-12)


def test_mathieus_doubling_curves_are_scipys_characteristic_values():
    """The period-doubling curves of Mathieu's rest in (a, q), q from 0.5 to
    3, from the first and second doublings along a: b₁(q) and a₁(q), SciPy's
    characteristic values, at every point."""
    c = pendula.load(model_path("mathieu")).curve("PD", ("a", -4.0, 6.0), ("q", 0.5, 3.0), starts=[1, 2])
    assert c.condition == "PD" and (c.first, c.second) == ("a", "q") and c.complete
    b1, a1 = c.curves
    assert [b1.start, a1.start] == [1, 2] and b1.rest and a1.rest
    assert len(b1.first) > 5 and abs(b1.second[-1] - 3.0) < 1e-12
    np.testing.assert_allclose(b1.first, mathieu_b(1, b1.second), atol=1e-8)
    np.testing.assert_allclose(a1.first, mathieu_a(1, a1.second), atol=1e-8)
    assert json.loads(c.to_json())["header"]["condition"] == "PD"

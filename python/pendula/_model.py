"""A model file and the questions asked of it, one call each."""

from __future__ import annotations

import json
import os
import sys
from typing import Any, Callable, Sequence, Union

import numpy as np

from . import _native
from ._results import (
    Branch,
    Chart,
    CheckReport,
    CoupledSlowFlow,
    Curve,
    Curves,
    ModeDrawing,
    Modes,
    Derivation,
    Equilibria,
    Orbit,
    Response,
    Simulation,
    SlowFlow,
    Solution,
    SteadyStates,
)

#: a start: "series", "zero", or a state (numbers, or expressions of the parameters)
Initial = Union[str, Sequence[Union[float, str]], None]
#: progress: None (off), True (tqdm when installed, else a line on stderr), or f(done, total)
Progress = Union[bool, Callable[[int, int], Any], None]


def load(path: str | os.PathLike[str]) -> "Model":
    """Read and validate the model file at ``path`` (format: derivations/README.md).
    A wrong file raises ``ModelError`` naming the file, the field and line:column."""
    return Model(_native.load(os.fspath(path)))


class _Bar:
    """A tqdm bar (a line on stderr without tqdm) fed (done, total), closed at the end."""

    def __init__(self) -> None:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            self.bar = None
        else:
            self.bar = tqdm(total=0)

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            print(f"\rpendula: {done}/{total}", end="", file=sys.stderr, flush=True)
            return
        self.bar.total = total
        self.bar.n = done
        self.bar.refresh()

    def close(self) -> None:
        if self.bar is None:
            print(file=sys.stderr)
        else:
            self.bar.close()


def _progress(progress: Progress) -> Callable[[int, int], Any] | None:
    """The callback for ``progress``: off by default."""
    if progress is None or progress is False:
        return None
    if progress is True:
        return _Bar()
    if callable(progress):
        return progress
    raise TypeError(f"progress: {progress!r} is neither None, a bool nor a callable (done, total)")


def _close(callback: Any) -> None:
    if isinstance(callback, _Bar):
        callback.close()


def _branch(vary: str, points: list[dict[str, Any]], complete: bool, reason: str, second: Branch | None, doc: str) -> Branch:
    return Branch(
        vary=vary,
        values=np.array([p["value"] for p in points]),
        periods=np.array([p["period"] for p in points]),
        max=np.array([p["max"] for p in points]),
        stable=np.array([p["stable"] for p in points], dtype=bool),
        tags=[p["tag"] for p in points],
        multipliers=[np.array([complex(z["re"], z["im"]) for z in p["multipliers"]]) for p in points],
        states=np.array([p["state"] for p in points]),
        complete=complete,
        reason=reason,
        switched=second,
        _json=doc,
    )


def _equilibria(
    vary: str, b: dict[str, Any], complete: bool, second: Equilibria | None, cycles: Branch | None, doc: str
) -> Equilibria:
    points = b["points"]
    return Equilibria(
        vary=vary,
        values=np.array([p["value"] for p in points], dtype=float),
        coordinates=np.array([p["coordinates"] for p in points], dtype=float),
        eigenvalues=[np.array([complex(z["re"], z["im"]) for z in p["eigenvalues"]]) for p in points],
        stable=np.array([p["stable"] for p in points], dtype=bool),
        tags=[p["tag"] for p in points],
        hopf=[
            (p["value"], p["hopf"]["frequency"], p["hopf"]["lyapunov"], p["hopf"]["criticality"])
            for p in points
            if p["hopf"] is not None
        ],
        complete=complete,
        reason=b["reason"],
        switched=second,
        cycles=cycles,
        _json=doc,
    )


class Model:
    """A model file read and validated: its coordinates, parameters and variants."""

    def __init__(self, native: Any) -> None:
        self._m = native

    name = property(lambda self: self._m.name, doc="The model's name.")
    path = property(lambda self: self._m.path, doc="The file it was read from.")
    coordinates = property(lambda self: self._m.coordinates, doc="The generalized coordinates.")
    parameters = property(lambda self: self._m.parameters, doc="The parameters.")
    variants = property(lambda self: self._m.variants, doc="The variants' names.")
    default_variant = property(lambda self: self._m.default_variant, doc="The default variant.")
    has_scaling = property(lambda self: self._m.has_scaling, doc="Whether it has a [scaling] (a large parameter).")

    def __repr__(self) -> str:
        return f"pendula.Model({self.name!r}, coordinates={self.coordinates}, parameters={self.parameters})"

    def check(self, variant: str | None = None) -> CheckReport:
        """``pendula check``: the model's [[checks]] and its Euler–Lagrange
        equations against exact derivatives."""
        text, failure = self._m.check(variant)
        return CheckReport(text, failure)

    def derive(self, order: int | None = None, variant: str | None = None) -> Derivation:
        """``pendula derive``: the equations of motion and their series to
        ``order`` in 1/μ (default 3; the exact equations alone without a scaling)."""
        return Derivation._of(self._m.derive(order, variant))

    def solve(
        self,
        order: int | None = None,
        variant: str | None = None,
        parametric: str | None = None,
        set: dict[str, float] | None = None,  # noqa: A002 (the CLI's option)
    ) -> Solution:
        """``pendula solve``: the periodic solution of the hierarchy to ``order``,
        every coefficient an exact rational function of the parameters
        (``parametric="NAME:ORDER"``: a Hill operator as a series in NAME;
        ``set``: harmonic balance at values)."""
        return Solution._of(self._m.solve(order, variant, parametric, set))

    def lindstedt(
        self,
        coordinate: str,
        amplitude: str,
        order: int | None = None,
        variant: str | None = None,
        convention: str = "first-harmonic",
    ) -> Solution:
        """``pendula solve --lindstedt Q:A``: the free oscillation of ``coordinate``
        with amplitude named ``amplitude``, by Lindstedt–Poincaré."""
        return Solution._of(self._m.lindstedt(coordinate, amplitude, order, variant, convention))

    def modes(
        self,
        at: dict[str, str | float] | None = None,
        set: dict[str, float] | None = None,  # noqa: A002
        variant: str | None = None,
    ) -> Modes:
        """``pendula modes``: every equilibrium of the exact equations (or the
        point ``at``, every coordinate given; an angle as a multiple of
        ``pi/2`` or an expression without pi), each with M, C, G, K, N, the
        characteristic polynomial, the natural frequencies and mode shapes in
        closed form, and, with every parameter in ``set``, the eigenvalues and
        the stability verdict; with every parameter given, the undamped modes
        drawn (``Modes.drawings``)."""
        at_pairs = None if at is None else [(str(k), str(v)) for k, v in at.items()]
        set_pairs = None if set is None else [(str(k), float(v)) for k, v in set.items()]
        doc, text, latex, drawn = self._m.modes(at_pairs, set_pairs, variant)
        drawings = [
            ModeDrawing(equilibrium=e, mode=k, frequency_squared=w2, rest=np.array(r), plus=np.array(p), minus=np.array(m))
            for e, k, w2, r, p, m in drawn
        ]
        return Modes(json.loads(doc), doc, text, latex, drawings)

    def resonance(
        self,
        resonance: str | list[str],
        variant: str | None = None,
        order: int = 1,
        convention: str = "first-harmonic",
    ) -> SlowFlow | CoupledSlowFlow:
        """``pendula solve --resonance "P = P0 + SIGMA*mu^-K" [--resonance ...]``:
        the slow flow near the resonance (one coordinate: with its response
        relation and backbone), or, for several coordinates or declarations,
        the coupled slow flow: the O(1) modes, the resonances found among them,
        the flow in modal amplitudes and phases, its quadratic integrals.
        ``order=2`` (one coordinate, ``--order 2``) adds the terms of order
        mu^-2K, the backbone's amplitude in ``convention`` (``"first-harmonic"``
        or ``"initial"``, the turning point)."""
        texts = [resonance] if isinstance(resonance, str) else list(resonance)
        if not all(isinstance(t, str) for t in texts):
            raise TypeError("resonance: a declaration or a list of declarations (str)")
        doc, latex, formulas = self._m.resonance(texts, variant, order, convention)
        if formulas is not None:
            return CoupledSlowFlow(json.loads(doc), json.loads(formulas), doc, latex)
        return SlowFlow(json.loads(doc), doc, latex)

    def simulate(
        self,
        set: dict[str, float],  # noqa: A002
        variant: str | None = None,
        t_end: float | None = None,
        samples: int = 1000,
        method: str = "dop853",
        rtol: float = 1e-10,
        steps: int = 100,
        initial: Initial = None,
    ) -> Simulation:
        """``pendula simulate``: a trajectory of the scaled equations from
        ``initial`` (default: the closed-form series at τ = 0) to ``t_end``
        (default 20π), DOP853 or RK4 (``steps`` per 2π)."""
        doc, t, y, state = _native.simulate(self._m, set, variant, t_end, samples, method, rtol, steps, initial)
        return Simulation(t, y, state, doc)

    def stability(
        self,
        set: dict[str, float],  # noqa: A002
        variant: str | None = None,
        period: float | str | None = None,
        amplitude: tuple[str, float] | None = None,
        energy: float | None = None,
        period_guess: float | None = None,
        initial: Initial = None,
    ) -> Orbit:
        """``pendula stability``: one periodic orbit by shooting and its Floquet
        multipliers. A forced orbit has the forcing's period (or ``period``); a
        member of a conservative family is picked by ``amplitude=("q", A)``,
        ``energy`` or ``period``; a limit cycle starts from ``initial``."""
        doc, state, multipliers = _native.stability(
            self._m, set, variant, period, amplitude, energy, period_guess, initial
        )
        d = json.loads(doc)
        return Orbit(d["period"], state, multipliers, d["stable"], d["period_source"], d, doc)

    def chart(
        self,
        x: tuple[str, float, float, int],
        y: tuple[str, float, float, int] | None = None,
        set: dict[str, float] | None = None,  # noqa: A002
        variant: str | None = None,
        period: str | None = None,
        initial: Initial = None,
        rtol: float | None = None,
        threads: int | None = None,
        progress: Progress = None,
    ) -> Chart:
        """``pendula chart``: the stability of the periodic orbit over a grid of
        one or two parameters (``x=("a", -1, 6, 200)``), on every core (or
        ``threads``), the GIL released; Ctrl-C stops it within a second."""
        callback = _progress(progress)
        try:
            doc, modulus, cls = _native.chart(self._m, x, y, set, variant, period, initial, rtol, threads, callback)
        finally:
            _close(callback)
        cells = json.loads(doc)["cells"]
        nx = modulus.shape[1]
        xs = np.array([c["x"] for c in cells[:nx]], dtype=float)
        ys = None if y is None else np.array([c["y"] for c in cells[::nx]], dtype=float)
        return Chart(x[0], xs, None if y is None else y[0], ys, modulus, cls, doc)

    def continuation(
        self,
        vary: tuple[str, float, float],
        set: dict[str, float] | None = None,  # noqa: A002
        variant: str | None = None,
        initial: Initial = None,
        amplitude: tuple[str, float] | None = None,
        energy: float | None = None,
        period: str | None = None,
        max_points: int = 200,
        step: float | None = None,
        segments: int = 1,
        rtol: float | None = None,
        switch: str | None = None,
        progress: Progress = None,
    ) -> Branch:
        """``pendula continue``: the branch of periodic orbits through the one at
        ``vary[1]``, followed by pseudo-arclength toward ``vary[2]``, with its
        bifurcations located and tagged; ``switch="PD"`` (or ``"BP"``) also
        follows the branch that leaves it at its first period doubling (branch
        point): ``Branch.switched``."""
        callback = _progress(progress)
        try:
            doc, complete = _native.continuation(
                self._m, vary, set, variant, initial, amplitude, energy, period,
                max_points, step, segments, rtol, switch, callback,
            )
        finally:
            _close(callback)
        d = json.loads(doc)
        second = None
        if len(d["branches"]) > 1:
            b = d["branches"][1]
            second = _branch(vary[0], b["points"], b["complete"], b["reason"], None, doc)
        b = d["branches"][0]
        return _branch(vary[0], b["points"], complete, d["reason"], second, doc)

    def equilibria(
        self,
        vary: tuple[str, float, float],
        set: dict[str, float] | None = None,  # noqa: A002
        variant: str | None = None,
        initial: Initial = None,
        max_points: int = 400,
        step: float | None = None,
        switch: str | None = None,
        progress: Progress = None,
    ) -> Equilibria:
        """``pendula continue --equilibria``: the branch of equilibria through
        the one near ``initial`` (rest at the origin by default) at
        ``vary[1]``, followed toward ``vary[2]``, with the eigenvalues at each
        point and its folds, branch points and Hopf points (with the first
        Lyapunov coefficient) located; ``switch="BP"`` also follows the branch
        crossing at the first branch point (``Equilibria.switched``),
        ``switch="Hopf"`` the limit cycles born at the first Hopf point
        (``Equilibria.cycles``)."""
        callback = _progress(progress)
        try:
            doc, complete = _native.equilibria(
                self._m, vary, set, variant, initial, max_points, step, switch, callback,
            )
        finally:
            _close(callback)
        d = json.loads(doc)
        second = None
        if len(d["branches"]) > 1:
            b = d["branches"][1]
            second = _equilibria(vary[0], b, b["complete"], None, None, doc)
        cycles = None
        if d["cycles"] is not None:
            c = d["cycles"]
            b = c["branches"][0]
            cycles = _branch(vary[0], b["points"], c["complete"], c["reason"], None, json.dumps(c))
        return _equilibria(vary[0], d["branches"][0], complete, second, cycles, doc)

    def curve(
        self,
        kind: str,
        first: tuple[str, float, float],
        second: tuple[str, float, float],
        set: dict[str, float] | None = None,  # noqa: A002
        variant: str | None = None,
        initial: Initial = None,
        period: str | None = None,
        starts: int | Sequence[int] = 1,
        max_points: int = 400,
        step: float | None = None,
        segments: int = 1,
        rtol: float | None = None,
        progress: Progress = None,
    ) -> Curves:
        """``pendula continue --curve``: the curve of folds (``kind="fold"``),
        period doublings (``"PD"``) or Neimark–Sacker points (``"NS"``) in
        (``first``, ``second``), each given as (name, FROM, TO), from the
        ``starts``-th point(s) of that kind on the branch in ``first`` at
        ``second``'s FROM (of rest, the zeros of the condition along
        ``first``); ``second`` runs from FROM toward TO, ``first`` is free
        within its interval; codimension-two points located on it."""
        ks = [starts] if isinstance(starts, int) else list(starts)
        callback = _progress(progress)
        try:
            doc, complete = _native.curve(
                self._m, kind, first, second, set, variant, initial, period, ks,
                max_points, step, segments, rtol, callback,
            )
        finally:
            _close(callback)
        d = json.loads(doc)
        curves = [
            Curve(
                start=c["start"],
                rest=c["rest"],
                tests=list(c["tests"]),
                first=np.array([p["first"] for p in c["points"]], dtype=float),
                second=np.array([p["second"] for p in c["points"]], dtype=float),
                periods=np.array([p["period"] for p in c["points"]], dtype=float),
                states=np.array([p["state"] for p in c["points"]], dtype=float),
                values=np.array([p["tests"] for p in c["points"]], dtype=float),
                torus=[p["torus"] for p in c["points"]],
                tags=[p["tag"] for p in c["points"]],
                complete=c["complete"],
                reason=c["reason"],
            )
            for c in d["curves"]
        ]
        h = d["header"]
        return Curves(h["condition"], h["first"]["name"], h["second"]["name"], curves, complete, doc)

    def response(
        self,
        resonance: str | list[str],
        vary: tuple[str, float, float],
        set: dict[str, float] | None = None,  # noqa: A002
        variant: str | None = None,
        amplitude_max: float | None = None,
        points: int = 1000,
    ) -> Response | SteadyStates:
        """``pendula response``: the fixed points of the slow flow along the
        amplitude over a range of the detuning, with their stability, folds
        and the backbone; for a coupled flow (several coordinates or
        declarations), every fixed point at each of ``points`` detunings
        (homotopy continuation), with its stability, kind and the bifurcations
        between samples."""
        texts = [resonance] if isinstance(resonance, str) else list(resonance)
        if not all(isinstance(t, str) for t in texts):
            raise TypeError("resonance: a declaration or a list of declarations (str)")
        doc, coupled = _native.response(self._m, texts, vary, set, variant, amplitude_max, points)
        d = json.loads(doc)
        if coupled:
            states = d["states"]
            return SteadyStates(
                detuning=np.array([s["detuning"] for s in states], dtype=float),
                amplitudes=np.array([s["amplitudes"] for s in states], dtype=float).reshape(len(states), -1),
                cartesian=np.array([s["cartesian"] for s in states], dtype=float).reshape(len(states), -1),
                stable=np.array([s["stable"] for s in states], dtype=bool),
                kind=[s["kind"] for s in states],
                events=[(e["detuning"], e["kind"], e["on"]) for e in d["events"]],
                _json=doc,
            )
        return Response(
            pieces=[np.array([[p["sigma"], p["amplitude"]] for p in b]) for b in d["branches"]],
            stable=[np.array([p["stable"] for p in b], dtype=bool) for b in d["branches"]],
            folds=[(f["sigma"], f["amplitude"]) for f in d["folds"]],
            backbone=np.array(d["backbone_curve"], dtype=float).reshape(-1, 2),
            relation=d["relation"],
            _json=doc,
        )

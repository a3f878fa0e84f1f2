"""The results of pendula's calls: plain Python values and NumPy arrays, each
with the command line's document (``to_json()``)."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._expr import Expression


def _expr(p: dict[str, str]) -> Expression:
    return Expression(p["text"], p["latex"])


def _math(latex: str) -> str:
    """A LaTeX fragment of pendula for MathJax: the comment lines dropped."""
    body = "\n".join(line for line in latex.splitlines() if not line.lstrip().startswith("%"))
    return f"$${body}$$"


@dataclass(frozen=True)
class CheckReport:
    """The checks of a model file: ``passed``, the report, the first failure."""

    text: str
    failure: str | None

    @property
    def passed(self) -> bool:
        return self.failure is None

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Derivation:
    """The Lagrangian, the Euler–Lagrange equations E_i = 0 (physical
    variables: q, q_t, q_tt), the scaled accelerations and their series in 1/μ."""

    time: str
    coordinates: list[str]
    kinetic: Expression
    potential: Expression
    lagrangian: Expression
    equations: list[Expression]
    scaled_time: str
    scaled_coordinates: list[str]
    accelerations: dict[str, Expression]
    series: dict[str, list[tuple[int, Expression]]]
    _native: Any = field(repr=False, compare=False)

    @classmethod
    def _of(cls, native: Any) -> "Derivation":
        f = json.loads(native.formulas())
        return cls(
            time=f["time"],
            coordinates=f["coordinates"],
            kinetic=_expr(f["kinetic"]),
            potential=_expr(f["potential"]),
            lagrangian=_expr(f["lagrangian"]),
            equations=[_expr(e) for e in f["equations"]],
            scaled_time=f["scaled_time"],
            scaled_coordinates=f["scaled_coordinates"],
            accelerations={q: _expr(a) for q, a in zip(f["scaled_coordinates"], f["accelerations"])},
            series={q: [(k, _expr(e)) for k, e in s] for q, s in zip(f["scaled_coordinates"], f["series"])},
            _native=native,
        )

    def to_json(self) -> str:
        """The document of ``pendula derive --format json``."""
        return self._native.document()

    def text(self) -> str:
        """The document of ``pendula derive``."""
        return self._native.text()

    def latex(self) -> str:
        """The document of ``pendula derive --format latex``."""
        return self._native.latex()

    def _repr_latex_(self) -> str:
        return _math(self.latex())


@dataclass(frozen=True)
class Resonance:
    """A resonant denominator D_n: the solution does not exist where it vanishes."""

    harmonic: int
    order: int
    denominator: Expression


@dataclass(frozen=True)
class Solution:
    """A closed-form periodic solution q_i = Σ_k μ^-k q_ik: forced (the
    hierarchy's, in τ) or free (Lindstedt's, in the strained time θ = ω τ,
    with ω = Σ_k μ^-k ω_k). Call it to evaluate: ``s(tau, **values)``."""

    time: str
    large_parameter: str
    coordinates: list[str]
    orders: dict[str, list[Expression]]
    frequency: list[Expression]
    resonances: list[Resonance]
    free: bool
    _native: Any = field(repr=False, compare=False)

    @classmethod
    def _of(cls, native: Any) -> "Solution":
        f = json.loads(native.formulas())
        return cls(
            time=f["time"],
            large_parameter=f["large_parameter"],
            coordinates=f["coordinates"],
            orders={q: [_expr(e) for e in o] for q, o in zip(f["coordinates"], f["orders"])},
            frequency=[_expr(e) for e in f["frequency"]],
            resonances=[Resonance(n, k, _expr(d)) for n, k, d in f["resonances"]],
            free=native.free,
            _native=native,
        )

    def __call__(self, tau: Any, **values: float) -> np.ndarray:
        """The state (coordinates, then their τ-derivatives) at the times
        ``tau`` (a number or an array) and the parameter values (every one,
        μ included): shape (2n, len(tau)), or (2n,) for a number."""
        import warnings

        t = np.asarray(tau, dtype=float)
        y, near = self._native.evaluate(np.ascontiguousarray(t.ravel()), values)
        for w in near:
            warnings.warn(f"pendula: {w}", stacklevel=2)
        return y[:, 0] if t.ndim == 0 else y.reshape((y.shape[0],) + t.shape)

    def to_json(self, set: dict[str, float] | None = None) -> str:  # noqa: A002 (the CLI's option)
        """The document of ``pendula solve --format json`` (with ``set``: the
        coefficients at those values)."""
        return self._native.document(set)

    def latex(self) -> str:
        """The document of ``pendula solve --format latex``."""
        return self._native.latex()

    def _repr_latex_(self) -> str:
        return _math(self.latex())


@dataclass(frozen=True)
class SlowFlow:
    """The slow flow near a resonance (multiple scales, first or second
    order): the document of ``pendula solve --resonance``."""

    document: dict[str, Any]
    _json: str = field(repr=False)
    _latex: str = field(repr=False)

    @property
    def order(self) -> int:
        """1 or 2: the order in mu^-K."""
        return int(self.document["order"])

    def to_json(self) -> str:
        return self._json

    def latex(self) -> str:
        return self._latex

    def _repr_latex_(self) -> str:
        return _math(self._latex)


@dataclass(frozen=True)
class ModeDrawing:
    """One undamped mode of one equilibrium drawn (``pendula modes --plot``):
    the chain from the origin through the bodies in the model file's order,
    in picture coordinates (gravity down), at rest and displaced by plus and
    minus the mode's shape (its largest body displacement 15 % of the
    system's size). Arrays of shape (1 + bodies, 2)."""

    equilibrium: int
    mode: int
    frequency_squared: float
    rest: np.ndarray
    plus: np.ndarray
    minus: np.ndarray


@dataclass(frozen=True)
class Modes:
    """The equilibria of a model and their modes: the document of
    ``pendula modes``; with every parameter given, the undamped modes drawn."""

    document: dict[str, Any]
    _json: str = field(repr=False)
    _text: str = field(repr=False)
    _latex: str = field(repr=False)
    drawings: list[ModeDrawing] = field(default_factory=list, repr=False)

    @property
    def equilibria(self) -> list[dict[str, Any]]:
        """One entry per equilibrium: position, matrices, characteristic
        polynomial, modes, and at numbers eigenvalues and stability."""
        return list(self.document["equilibria"])

    def to_json(self) -> str:
        return self._json

    def text(self) -> str:
        return self._text

    def latex(self) -> str:
        return self._latex

    def _repr_latex_(self) -> str:
        # the document's display equations (M, K, P, the roots) for MathJax
        blocks = [b.strip() for b in re.findall(r"\\\[(.*?)\\\]", self._latex, flags=re.S)]
        return "$$\\begin{gathered}" + " \\\\ ".join(blocks) + "\\end{gathered}$$"


@dataclass(frozen=True)
class CoupledSlowFlow:
    """The coupled slow flow (first-order multiple scales over the O(1)
    modes): the document of ``pendula solve --resonance`` for a model with
    several coordinates or declarations, and its formulas."""

    document: dict[str, Any]
    _formulas: dict[str, Any] = field(repr=False)
    _json: str = field(repr=False)
    _latex: str = field(repr=False)

    @property
    def frequencies(self) -> list[str]:
        """The O(1) frequencies, exact (``"1/2"``)."""
        return [m["frequency"] for m in self.document["modes"]]

    @property
    def resonances(self) -> list[str]:
        """The resonances found among them (``"w2 = 2*w1"``)."""
        return [r["relation"] for r in self.document["resonances"]]

    def _flow(self, key: str, radial: str) -> dict[str, Expression]:
        t = self._formulas["slow_time"]
        out: dict[str, Expression] = {}
        for (u, v), (fu, fv) in self._formulas[key]:
            out[f"d{u}/d{t}"] = _expr(fu)
            out[(radial + f"d{v}/d{t}").format(u=u)] = _expr(fv)
        return out

    @property
    def cartesian(self) -> dict[str, Expression]:
        """``{"dX1/dT": …, "dY1/dT": …, …}``."""
        return self._flow("cartesian", "")

    @property
    def polar(self) -> dict[str, Expression]:
        """``{"da1/dT": …, "a1*dbeta1/dT": …, …}``."""
        return self._flow("polar", "{u}*")

    @property
    def reconstitution(self) -> dict[str, Expression]:
        """Each coordinate from the modal amplitudes and phases."""
        return {q: _expr(e) for q, e in self._formulas["reconstitution"]}

    @property
    def invariants(self) -> list[Expression]:
        """The quadratic integrals of the flow."""
        return [_expr(e) for e in self._formulas["invariants"]]

    def to_json(self) -> str:
        return self._json

    def latex(self) -> str:
        return self._latex

    def _repr_latex_(self) -> str:
        return _math(self._latex)


@dataclass(frozen=True)
class SteadyStates:
    """Every fixed point of a coupled slow flow at each sample of the detuning:
    the document of ``pendula response`` for a coupled flow. Row k of
    ``amplitudes`` (aᵢ) and ``cartesian`` (X₁, Y₁, …) is the fixed point at
    ``detuning[k]``; ``kind`` is ``rest``, ``mode I`` or ``coupled``; each event
    is (detuning, ``fold``/``pitchfork``/``hopf``, the kind concerned)."""

    detuning: np.ndarray
    amplitudes: np.ndarray
    cartesian: np.ndarray
    stable: np.ndarray
    kind: list[str]
    events: list[tuple[float, str, str]]
    _json: str = field(repr=False)

    def to_json(self) -> str:
        """The document of ``pendula response --format json``."""
        return self._json


@dataclass(frozen=True)
class Simulation:
    """A trajectory: ``t`` (N,), ``y`` (N, 2n), the state's names."""

    t: np.ndarray
    y: np.ndarray
    state: list[str]
    _json: str = field(repr=False)

    def to_json(self) -> str:
        """The document of ``pendula simulate --format json``."""
        return self._json


@dataclass(frozen=True)
class Orbit:
    """A periodic orbit: its period, its start state, its Floquet multipliers
    (the trivial ones left out) and the verdict."""

    period: float
    state: np.ndarray
    multipliers: np.ndarray
    stable: bool
    period_source: str
    document: dict[str, Any] = field(repr=False)
    _json: str = field(repr=False, default="")

    @property
    def verdict(self) -> str:
        return "stable" if self.stable else "unstable"

    def to_json(self) -> str:
        """The document of ``pendula stability --format json``."""
        return self._json


#: the classes of a chart's cells, by their code in ``Chart.cls``
CELL_CLASSES = ("stable", "unstable", "filtered", "failed")


@dataclass(frozen=True)
class Chart:
    """A stability chart: the axes' values, the largest multiplier modulus
    per cell (NaN where no orbit was found) and the class code per cell
    (``CELL_CLASSES``), both of shape (len(y), len(x))."""

    x_name: str
    x: np.ndarray
    y_name: str | None
    y: np.ndarray | None
    max_modulus: np.ndarray
    cls: np.ndarray
    _json: str = field(repr=False)

    @property
    def failed(self) -> list[tuple[float, float | None]]:
        """The cells with no orbit, as (x, y)."""
        js, is_ = np.nonzero(self.cls == 3)
        return [(float(self.x[i]), None if self.y is None else float(self.y[j])) for j, i in zip(js, is_)]

    def to_json(self) -> str:
        """The document of ``pendula chart --format json``."""
        return self._json


@dataclass(frozen=True)
class Branch:
    """A branch of periodic orbits: per point the parameter's value, the
    period, the largest excursion of each coordinate, the stability and the
    bifurcation tag ("" or fold, PD, NS, BP, Krein), and its start state
    (``states``, one row per point); ``switched`` the branch switched to
    (``switch=``), or None. ``to_json()`` is the whole document."""

    vary: str
    values: np.ndarray
    periods: np.ndarray
    max: np.ndarray
    stable: np.ndarray
    tags: list[str]
    multipliers: list[np.ndarray]
    states: np.ndarray
    complete: bool
    reason: str
    switched: "Branch | None"
    _json: str = field(repr=False)

    @property
    def tagged(self) -> list[tuple[str, float]]:
        """The tagged points: (tag, value)."""
        return [(t, float(v)) for t, v in zip(self.tags, self.values) if t]

    def to_json(self) -> str:
        """The document of ``pendula continue --format json``."""
        return self._json


@dataclass(frozen=True)
class Equilibria:
    """A branch of equilibria: per point the parameter's value, the
    coordinates (one row per point; the velocities are zero), the eigenvalues
    of the first-order system's Jacobian, the stability and the bifurcation
    tag ("" or fold, BP, Hopf, Krein); ``hopf`` the Hopf points as (value,
    frequency, first Lyapunov coefficient, criticality); ``switched`` the
    branch crossing at the first branch point (``switch="BP"``), or None;
    ``cycles`` the limit cycles born at the first Hopf point
    (``switch="Hopf"``), a ``Branch``, or None. ``to_json()`` is the whole
    document."""

    vary: str
    values: np.ndarray
    coordinates: np.ndarray
    eigenvalues: list[np.ndarray]
    stable: np.ndarray
    tags: list[str]
    hopf: list[tuple[float, float, float, str]]
    complete: bool
    reason: str
    switched: "Equilibria | None"
    cycles: "Branch | None"
    _json: str = field(repr=False)

    @property
    def tagged(self) -> list[tuple[str, float]]:
        """The tagged points: (tag, value)."""
        return [(t, float(v)) for t, v in zip(self.tags, self.values) if t]

    def to_json(self) -> str:
        """The document of ``pendula continue --equilibria --format json``."""
        return self._json


@dataclass(frozen=True)
class Curve:
    """A curve of bifurcations in two parameters (A, B): per point A
    (``first``), B (``second``), the orbit's period, its start state (one
    row per point), the test functions' values (one column per ``tests``
    name), whether an NS curve's pair is on the unit circle (``torus``:
    True, False for a neutral saddle, None on other curves) and the tag of
    a codimension-two point ("" or CP, LPPD, GPD, R1..R4, turn); ``start``
    the point of its kind it started from, ``rest`` whether it is a curve
    of a parametric model's trivial orbit."""

    start: int
    rest: bool
    tests: list[str]
    first: np.ndarray
    second: np.ndarray
    periods: np.ndarray
    states: np.ndarray
    values: np.ndarray
    torus: list[bool | None]
    tags: list[str]
    complete: bool
    reason: str

    @property
    def tagged(self) -> list[tuple[str, float, float]]:
        """The tagged points: (tag, A, B)."""
        return [(t, float(a), float(b)) for t, a, b in zip(self.tags, self.first, self.second) if t]


@dataclass(frozen=True)
class Curves:
    """Curves of folds, period doublings or Neimark–Sacker points
    (``condition``: fold, PD, NS) in the plane of ``first`` and ``second``:
    the document of ``pendula continue --curve``; ``complete`` whether
    every curve got where it was asked. ``to_json()`` is the document."""

    condition: str
    first: str
    second: str
    curves: list[Curve]
    complete: bool
    _json: str = field(repr=False)

    def to_json(self) -> str:
        """The document of ``pendula continue --curve --format json``."""
        return self._json


@dataclass(frozen=True)
class Response:
    """The response near a resonance: its pieces (σ, a, stable), its folds and
    the backbone."""

    pieces: list[np.ndarray]
    stable: list[np.ndarray]
    folds: list[tuple[float, float]]
    backbone: np.ndarray
    relation: str
    _json: str = field(repr=False)

    def to_json(self) -> str:
        """The document of ``pendula response --format json``."""
        return self._json

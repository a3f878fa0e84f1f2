"""pendula: Lagrangian mechanics from model files.

Euler–Lagrange equations derived exactly, series in a large parameter μ,
closed-form periodic solutions with every resonant denominator named,
free oscillations (Lindstedt–Poincaré), slow flows near resonances,
trajectories, periodic orbits with their Floquet multipliers, stability
charts and branches of orbits::

    import pendula
    m = pendula.load("derivations/simple_pendulum.toml")
    d = m.derive(order=2)
    d.series["q"]                       # [(0, -q), (2, 1/6*q^3)]
    o = m.stability(set={"mu": 10}, amplitude=("q", 1.0))
    o.period, o.multipliers

Every call is one of the command line's commands, its keywords named as the
command's options, its result an object with NumPy arrays and the command's
JSON document (``to_json()``). Symbolica, which pendula uses for its
algebra, is used under its own licence, which the user holds; the exported
artefacts (Rust, LaTeX, JSON) do not depend on it.
"""

from __future__ import annotations

from ._expr import Expression
from ._model import Model, load
from ._native import (
    AnalysisError,
    CheckError,
    DeriveError,
    EvaluateError,
    ModelError,
    NumericError,
    PendulaError,
    SolveError,
    __version__,
)
from ._results import (
    CELL_CLASSES,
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
    Resonance,
    Response,
    Simulation,
    SlowFlow,
    Solution,
    SteadyStates,
)

__all__ = [
    "AnalysisError",
    "Branch",
    "CELL_CLASSES",
    "Chart",
    "CheckError",
    "CheckReport",
    "CoupledSlowFlow",
    "Curve",
    "Curves",
    "Derivation",
    "DeriveError",
    "Equilibria",
    "EvaluateError",
    "Expression",
    "Model",
    "ModelError",
    "ModeDrawing",
    "Modes",
    "NumericError",
    "Orbit",
    "PendulaError",
    "Resonance",
    "Response",
    "Simulation",
    "SlowFlow",
    "SolveError",
    "Solution",
    "SteadyStates",
    "__version__",
    "load",
]

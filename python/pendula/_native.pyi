# The native module's interface (python/src/*.rs); checked against the module
# by `python -m mypy.stubtest pendula._native` in the Python tests.
from typing import Any, Callable, Sequence, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "AnalysisError", "CheckError", "Derivation", "DeriveError", "EvaluateError", "Model",
    "ModelError", "NumericError", "PendulaError", "Solution", "SolveError", "chart",
    "continuation", "curve", "equilibria", "load", "response", "simulate", "stability", "__version__",
]

class PendulaError(Exception): ...
class ModelError(PendulaError): ...
class DeriveError(PendulaError): ...
class SolveError(PendulaError): ...
class AnalysisError(PendulaError): ...
class NumericError(PendulaError): ...
class EvaluateError(PendulaError): ...
class CheckError(PendulaError): ...

@final
class Model:
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def coordinates(self) -> list[str]: ...
    @property
    def parameters(self) -> list[str]: ...
    @property
    def variants(self) -> list[str]: ...
    @property
    def default_variant(self) -> str: ...
    @property
    def has_scaling(self) -> bool: ...
    @property
    def unused_parameters(self) -> list[str]: ...
    def check(self, variant: str | None = None) -> tuple[str, str | None]: ...
    def derive(self, order: int | None = None, variant: str | None = None) -> Derivation: ...
    def solve(
        self,
        order: int | None = None,
        variant: str | None = None,
        parametric: str | None = None,
        set: dict[str, float] | None = None,
    ) -> Solution: ...
    def lindstedt(
        self,
        coordinate: str,
        amplitude: str,
        order: int | None = None,
        variant: str | None = None,
        convention: str = "first-harmonic",
    ) -> Solution: ...
    def modes(
        self,
        at: list[tuple[str, str]] | None = None,
        set: list[tuple[str, float]] | None = None,
        variant: str | None = None,
    ) -> tuple[
        str,
        str,
        str,
        list[tuple[int, int, float, list[tuple[float, float]], list[tuple[float, float]], list[tuple[float, float]]]],
    ]: ...
    def resonance(
        self, resonances: list[str], variant: str | None = None, order: int = 1, convention: str = "first-harmonic"
    ) -> tuple[str, str, str | None]: ...

@final
class Derivation:
    def document(self) -> str: ...
    def text(self) -> str: ...
    def latex(self) -> str: ...
    def formulas(self) -> str: ...

@final
class Solution:
    @property
    def free(self) -> bool: ...
    def document(self, set: dict[str, float] | None = None) -> str: ...
    def latex(self) -> str: ...
    def formulas(self) -> str: ...
    def evaluate(
        self, tau: npt.NDArray[np.float64], set: dict[str, float]
    ) -> tuple[npt.NDArray[np.float64], list[str]]: ...

def load(path: str) -> Model: ...
def simulate(
    model: Model,
    set: dict[str, float],
    variant: str | None = None,
    t_end: float | None = None,
    samples: int = 1000,
    method: str = "dop853",
    rtol: float = 1e-10,
    steps: int = 100,
    initial: str | Sequence[float | str] | None = None,
) -> tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64], list[str]]: ...
def stability(
    model: Model,
    set: dict[str, float],
    variant: str | None = None,
    period: float | str | None = None,
    amplitude: tuple[str, float] | None = None,
    energy: float | None = None,
    period_guess: float | None = None,
    initial: str | Sequence[float | str] | None = None,
) -> tuple[str, npt.NDArray[np.float64], npt.NDArray[np.complex128]]: ...
def chart(
    model: Model,
    x: tuple[str, float, float, int],
    y: tuple[str, float, float, int] | None = None,
    set: dict[str, float] | None = None,
    variant: str | None = None,
    period: str | None = None,
    initial: str | Sequence[float | str] | None = None,
    rtol: float | None = None,
    threads: int | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> tuple[str, npt.NDArray[np.float64], npt.NDArray[np.uint8]]: ...
def continuation(
    model: Model,
    vary: tuple[str, float, float],
    set: dict[str, float] | None = None,
    variant: str | None = None,
    initial: str | Sequence[float | str] | None = None,
    amplitude: tuple[str, float] | None = None,
    energy: float | None = None,
    period: str | None = None,
    max_points: int = 200,
    step: float | None = None,
    segments: int = 1,
    rtol: float | None = None,
    switch: str | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> tuple[str, bool]: ...
def equilibria(
    model: Model,
    vary: tuple[str, float, float],
    set: dict[str, float] | None = None,
    variant: str | None = None,
    initial: str | Sequence[float | str] | None = None,
    max_points: int = 400,
    step: float | None = None,
    switch: str | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> tuple[str, bool]: ...
def curve(
    model: Model,
    kind: str,
    first: tuple[str, float, float],
    second: tuple[str, float, float],
    set: dict[str, float] | None = None,
    variant: str | None = None,
    initial: str | Sequence[float | str] | None = None,
    period: str | None = None,
    starts: list[int] | None = None,
    max_points: int = 400,
    step: float | None = None,
    segments: int = 1,
    rtol: float | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> tuple[str, bool]: ...
def response(
    model: Model,
    resonances: list[str],
    vary: tuple[str, float, float],
    set: dict[str, float] | None = None,
    variant: str | None = None,
    amplitude_max: float | None = None,
    points: int = 1000,
) -> tuple[str, bool]: ...

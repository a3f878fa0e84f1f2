"""A formula printed by pendula: model-file syntax, LaTeX, and SymPy."""

from __future__ import annotations

import re

# the functions of the model-file syntax (everything else is a symbol)
_FUNCTIONS = frozenset(
    ["sin", "cos", "tan", "exp", "log", "sqrt", "sinh", "cosh", "tanh", "asin", "acos", "atan", "abs"]
)
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


class Expression:
    """One formula: ``str(e)`` is model-file syntax (it parses back, by pendula's
    parser, to the same value), ``e.latex`` LaTeX math; it renders in Jupyter
    (``_repr_latex_``) and converts to SymPy (``sympy.sympify(e)``)."""

    __slots__ = ("text", "latex")

    def __init__(self, text: str, latex: str) -> None:
        self.text = text
        self.latex = latex

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return f"Expression({self.text!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Expression) and other.text == self.text

    def __hash__(self) -> int:
        return hash(self.text)

    def _repr_latex_(self) -> str:
        return f"${self.latex}$"

    def symbols(self) -> list[str]:
        """The names in the formula other than functions and ``pi``, sorted."""
        return sorted({n for n in _NAME.findall(self.text) if n not in _FUNCTIONS and n != "pi"})

    def _sympy_(self):  # noqa: ANN202 (a SymPy expression; SymPy is optional)
        """The SymPy expression: what SymPy's own parser gives from ``str(e)``,
        every name a plain symbol (``E``, ``I``, ``S``, ``N`` too)."""
        import sympy
        from sympy.parsing.sympy_parser import parse_expr, standard_transformations, convert_xor

        names = {n: sympy.Symbol(n) for n in self.symbols()}
        names["pi"] = sympy.pi
        return parse_expr(self.text, local_dict=names, transformations=standard_transformations + (convert_xor,))

    def sympy(self):  # noqa: ANN201
        """The same as ``sympy.sympify(self)``."""
        return self._sympy_()

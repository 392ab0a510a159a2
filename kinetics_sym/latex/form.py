"""The printed form: :class:`Structured` (unevaluated tree, named sub-expressions, LaTeX)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

__all__ = ["Structured", "tree_ops"]


@lru_cache(maxsize=4096)
def tree_ops(tree) -> int:
    """``sympy.count_ops`` of an (unevaluated) tree, memoised."""
    return int(sp.count_ops(tree))


@dataclass(frozen=True)
class Structured:
    """A printed form: an unevaluated tree plus named sub-expressions printed beside it.

    Attributes
    ----------
    expr : sympy.Expr or sympy.Matrix
        Unevaluated tree (``sympy.Add/Mul/Pow`` with ``evaluate=False``), free in the symbols of
        ``names``.
    names : tuple of (sympy.Symbol, tree)
        Named sub-expressions, e.g. ``(H_THETA, <structured h_theta>)``.
    order : str or None
        ``order`` of ``sympy.latex`` ("none": the tree's own order).
    atoms : tuple of (sympy.Symbol, sympy.Expr)
        Printed placeholders (e.g. two-body averages <<...>>) and what they stand for.

    Examples
    --------
    >>> import sympy as sp
    >>> from kinetics_sym.symbols import alpha
    >>> tree = sp.Mul(sp.Add(1, -alpha, evaluate=False), sp.Add(1, alpha, evaluate=False),
    ...               evaluate=False)
    >>> form = Structured(tree)
    >>> print(form.latex())
    \\left(1 - \\alpha\\right) \\left(1 + \\alpha\\right)
    >>> form.value()
    (1 - alpha)*(alpha + 1)
    """

    expr: object
    names: tuple = ()
    order: str | None = "none"
    atoms: tuple = ()

    def value(self):
        """The evaluated SymPy expression (names substituted)."""
        value = self.expr.doit() if not isinstance(self.expr, sp.MatrixBase) else \
            self.expr.applyfunc(lambda e: e.doit())
        trees = {sym: tree.doit() for sym, tree in self.names}
        for _ in range(len(trees) + 1):   # a name's definition may use other names
            if not value.has(*trees):
                break
            value = value.subs(trees)
        return value.subs(dict(self.atoms)) if self.atoms else value

    def count_ops(self) -> int:
        """``sympy.count_ops`` of the printed tree plus those of its named sub-expressions
        (a matrix: the sum over its entries)."""
        trees = list(self.expr) if isinstance(self.expr, sp.MatrixBase) else [self.expr]
        return sum(tree_ops(t) for t in trees) + sum(tree_ops(t) for _, t in self.names)

    def latex(self) -> str:
        """LaTeX text: the expression, then ``, \\quad name = definition`` for each name."""
        def tex(e):
            return sp.latex(e, order=self.order)
        parts = [tex(self.expr)] + [f"{tex(s)} = {tex(t)}" for s, t in self.names]
        return r", \quad ".join(parts)



"""Exact Gaussian moments used by the collisional-moment engine.

With sigma-hat fixed to e_1 (isotropy), every collisional moment of a polynomial weighted by a
two-temperature Maxwellian reduces to (i) half-line moments of the normal relative velocity
g_1 > 0, (ii) full-line moments of one-dimensional Gaussians and (iii) moments of scalar products of
independent isotropic Gaussian vectors in a space of symbolic dimension n. Item (iii) uses the
vector form of Stein's lemma, E[(x_a.x_b) R] = s_a (n delta_ab E[R] + E[x_b.d_a R]), which reduces
the degree by one at each step and gives an exact polynomial in n.

Polynomials in n are tuples of ``fractions.Fraction`` (coefficient of n**k at index k) so that the
recursion is fast and exact; no SymPy objects on the hot path.
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import factorial

__all__ = ["half_line_moment", "full_line_moment", "IsotropicWick", "poly_add", "poly_scale",
           "poly_mul"]


def poly_add(a: tuple, b: tuple) -> tuple:
    """Sum of two polynomials in n given as coefficient tuples."""
    if len(a) < len(b):
        a, b = b, a
    out = list(a)
    for i, c in enumerate(b):
        out[i] += c
    return tuple(out)


def poly_scale(a: tuple, c) -> tuple:
    """Polynomial times a scalar."""
    return tuple(x * c for x in a)


def poly_mul(a: tuple, b: tuple) -> tuple:
    """Product of two polynomials in n."""
    out = [Fraction(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        if x:
            for j, y in enumerate(b):
                out[i + j] += x * y
    return tuple(out)


@lru_cache(maxsize=None)
def half_line_moment(k: int) -> tuple[Fraction, bool]:
    """E[Theta(x) x**k] for x ~ N(0, 1), as (rational, has_rt).

    The value is ``rational * rt`` if ``has_rt`` (odd k) with rt = 1/sqrt(2 pi), else
    ``rational`` (even k): for k = 2j+1 it is 2**j j! / sqrt(2 pi); for k = 2j, (2j-1)!!/2.
    """
    if k % 2:
        j = (k - 1) // 2
        return Fraction(2**j * factorial(j)), True
    return Fraction(_double_factorial(k - 1), 2), False


@lru_cache(maxsize=None)
def full_line_moment(k: int, variance: Fraction) -> Fraction:
    """E[x**k] for x ~ N(0, variance): (k-1)!! variance**(k/2) for even k, 0 for odd k."""
    if k % 2:
        return Fraction(0)
    return _double_factorial(k - 1) * Fraction(variance) ** (k // 2)


def _double_factorial(k: int) -> int:
    out = 1
    while k > 1:
        out *= k
        k -= 2
    return out


class IsotropicWick:
    """Moments of scalar products of independent isotropic Gaussian vectors in dimension n.

    Parameters
    ----------
    variances : sequence of Fraction
        Per-component variance s_a of each vector x_a ~ N(0, s_a I_n).

    Notes
    -----
    Monomials are exponent tuples over the ordered pairs ``self.pairs`` = [(a, b), a <= b]; the
    value of E[prod (x_a.x_b)**k_ab] is a polynomial in n (coefficient tuple).
    """

    def __init__(self, variances):
        self.variances = tuple(Fraction(v) for v in variances)
        k = len(self.variances)
        self.pairs = [(a, b) for a in range(k) for b in range(a, k)]
        self.index = {p: i for i, p in enumerate(self.pairs)}
        self._memo: dict[tuple, tuple] = {}

    def pair_index(self, a: int, b: int) -> int:
        """Position of the scalar product x_a.x_b in a monomial tuple."""
        return self.index[(a, b) if a <= b else (b, a)]

    def moment(self, mono: tuple) -> tuple:
        """E[monomial] as a polynomial in n (tuple of Fractions)."""
        memo = self._memo
        if mono in memo:
            return memo[mono]
        pos = next((i for i, e in enumerate(mono) if e), None)
        if pos is None:
            return (Fraction(1),)
        a, b = self.pairs[pos]
        rest = list(mono)
        rest[pos] -= 1
        rest_t = tuple(rest)
        total: tuple = (Fraction(0),)
        if a == b:
            total = poly_add(total, (Fraction(0),) + self.moment(rest_t))  # n * E[R]
        # E[x_b . d_a R]: x_b.d_a (x_c.x_d) = delta_ca x_b.x_d + delta_da x_b.x_c
        for i, e in enumerate(rest):
            if not e:
                continue
            c, d = self.pairs[i]
            for hit, other in ((c == a, d), (d == a, c)):
                if not hit:
                    continue
                new = list(rest)
                new[i] -= 1
                new[self.pair_index(b, other)] += 1
                total = poly_add(total, poly_scale(self.moment(tuple(new)), e))
        value = poly_scale(total, self.variances[a])
        memo[mono] = value
        return value

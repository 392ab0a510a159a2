"""The structuring search: a derived expression -> an unevaluated tree in physical combinations.

The derive layer returns canonical (factored or fully expanded) SymPy expressions. This module
turns one into a *structured form*: an unevaluated SymPy tree grouped in the combinations the
thesis prints (Table energy_production_rates, Eq. expr_theta_M, Table EPR_2body), with named
sub-expressions (h_theta, the reduced coefficients abar, bbar) printed beside it. The structured
form is computed from the derived expression by a fixed algorithm, never typed in:

1. Transcendental constants (pi, Gamma functions, square roots of numbers) are pulled out as one
   prefactor (``sympy.factor_terms``); the rest is a rational function.
2. The rational function is cancelled and its numerator and denominator are factored. Linear
   factors are printed as physical combinations, (1 + beta), (1 - beta), (1 + kappa), and a
   pair (1 - beta)(1 + beta) as (1 - beta^2).
3. The remaining polynomial is split about the physical anchors in a fixed order of *split
   variables* (:data:`SPLIT_ORDER`): the Sonine cumulants about 0, alpha about the elastic point
   alpha = 1 (in powers of 1 - alpha^2 when the dependence is even, else of 1 - alpha), beta
   about the Pidduck point beta = 1 (in powers of 1 - beta; a linear dependence also by its
   values at beta = +-1). Each coefficient is structured the same way with the remaining split
   variables: inside one bracket under the common prefactor, as its own cancelled term, or as
   "value at the anchor + leading coefficient x [combination + rest]" (thesis Eq.
   expr_theta_M's form of h_theta).
4. Among the candidates of every step (the splits above, then the factored polynomial, the
   polynomial as is or collected in each of its symbols) the one with the fewest
   ``sympy.count_ops`` wins; ties go to the first candidate in that fixed order. For expressions
   odd in alpha a rewrite in the reduced coefficients abar = (1 + alpha)/2,
   bbar = kappa (1 + beta)/(2 (1 + kappa)) (thesis Eq. red_coef_rest) competes the same way.
   The derived expression itself is a candidate, so no form is longer than it.
   ``simplify`` is never called.

The structured tree is exact: :meth:`Structured.value` rebuilds the evaluated expression, and
``tests/test_latex.py`` proves it equal to the derived one with
:func:`kinetics_sym.testing.assert_sym_equal`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from kinetics_sym.derive import two_body as _two_body
from kinetics_sym.latex.form import Structured, tree_ops
from kinetics_sym.symbols import X, a00_1, a02, a11, a2, a3, a20, alpha, beta, d_r, d_t, kappa
from kinetics_sym.symbols import theta

__all__ = ["structure_expression", "structure_groups", "H_THETA", "ABAR", "BBAR", "SPLIT_ORDER"]

#: Symbol of the named sub-expression h_theta (thesis Eq. expr_theta_M).
H_THETA = sp.Symbol("h_theta")
#: Reduced coefficients of restitution as printed symbols (thesis Eq. red_coef_rest), the
#: symbols of Table EPR_2body.
ABAR, BBAR = _two_body.ABAR, _two_body.BBAR
_REDUCED = {ABAR: (1 + alpha) / 2, BBAR: kappa * (1 + beta) / (2 * (1 + kappa))}
#: Split variables, in order, with their anchors: cumulants about 0, alpha about the elastic
#: point, beta about the Pidduck point.
SPLIT_ORDER = ((a2, 0), (a3, 0), (a20, 0), (a02, 0), (a11, 0), (a00_1, 0), (alpha, 1), (beta, 1))
#: Fixed order of symbols inside printed sums and products.
_SYMBOL_ORDER = (alpha, beta, ABAR, BBAR, kappa, theta, X, d_t, d_r)


# ----------------------------------------------------------------------------- tree builders
def _add(terms):
    flat = []
    for t in map(sp.sympify, terms):
        flat.extend(t.args if t.is_Add else [t] if t != 0 else [])
    if not flat:
        return sp.Integer(0)
    if len(flat) > 1 and all(t.could_extract_minus_sign() for t in flat):
        return _mul([-1, _add([_neg(t) for t in flat])])
    return flat[0] if len(flat) == 1 else sp.Add(*flat, evaluate=False)


def _neg(tree):
    """-tree without re-evaluating it."""
    if tree.is_Number:
        return -tree
    if tree.is_Mul and tree.args[0].is_Number:
        return _mul([-tree.args[0]] + list(tree.args[1:]))
    return _mul([-1, tree])


def _mul(factors):
    """Unevaluated product: number first, then the other factors in the given order."""
    number, rest = sp.Integer(1), []
    flat = []
    for f in map(sp.sympify, factors):
        flat.extend(f.args if f.is_Mul else [f])
    for f in flat:
        if f.is_Number:
            number *= f
        elif f != 1:
            rest.append(f)
    if number == 0:
        return sp.Integer(0)
    if not rest:
        return number
    if number == 1 and len(rest) == 1:
        return rest[0]
    return sp.Mul(*([number] if number != 1 else []), *rest, evaluate=False)


def _pow(base, exp):
    if exp == 0:
        return sp.Integer(1)
    return base if exp == 1 else sp.Pow(base, exp, evaluate=False)


def _sym_key(s):
    return (_SYMBOL_ORDER.index(s), "") if s in _SYMBOL_ORDER else (len(_SYMBOL_ORDER), str(s))


def _term_key(term):
    """Order of terms in a printed sum: lower total degree first, then by the symbol order."""
    syms = sorted(term.free_symbols, key=_sym_key)
    polynomial = term.is_polynomial(*syms)
    degree = sp.Poly(term, *syms).total_degree() if syms and polynomial else 0
    return (not polynomial, degree, [_sym_key(s) for s in syms], sp.default_sort_key(term))


def _tree(expr):
    """An evaluated expression as an unevaluated tree in the fixed print order."""
    if expr.is_Atom:
        return expr
    if expr.is_Add:
        terms = sorted(expr.args, key=_term_key)
        # no leading minus sign when the descending order avoids it ("d_t - 1", "1 - beta")
        if terms[0].could_extract_minus_sign():
            if not terms[-1].could_extract_minus_sign():
                terms.reverse()
            else:
                first = next((t for t in terms if not t.could_extract_minus_sign()), None)
                if first is not None:
                    terms.remove(first)
                    terms.insert(0, first)
        return _add([_tree(t) for t in terms])
    if expr.is_Mul:
        coeff, rest = expr.as_coeff_Mul()
        factors = sorted(sp.Mul.make_args(rest),
                         key=lambda f: (not f.is_Symbol, _sym_key(f) if f.is_Symbol else
                                        (0, ""), sp.default_sort_key(f)))
        return _mul([coeff] + [_tree(f) for f in factors])
    if expr.is_Pow:
        return _pow(_tree(expr.base), expr.exp)
    return expr.func(*[_tree(a) for a in expr.args])


def _ops(tree) -> int:
    return tree_ops(tree)


def _best(candidates):
    """The candidate tree with the fewest operations (first one on ties)."""
    return min(enumerate(candidates), key=lambda ic: (_ops(ic[1]), ic[0]))[1]


# ------------------------------------------------------------------------ physical factors
def _linear_combination(f):
    """(v + 1) -> (1 + v), (v - 1) -> -(1 - v) for split variables; None otherwise."""
    for v in (alpha, beta, kappa):
        if f == v + 1:
            return sp.Integer(1), _add([sp.Integer(1), v])
        if f == v - 1 and v != kappa:
            return sp.Integer(-1), _add([sp.Integer(1), _mul([-1, v])])
    return None


@lru_cache(maxsize=4096)
def _factor_product(expr):
    """(sign, [tree factor, ...]) of a factored polynomial, (1-v)(1+v) merged to (1 - v^2)."""
    coeff, pairs = sp.factor_list(expr)
    sign, out, seen = sp.sympify(coeff), [], {}
    for f, e in pairs:
        comb = _linear_combination(f)
        if comb is not None:
            s, tree = comb
            sign *= s**e
            seen[tree] = e
        else:
            out.append(_pow(_tree(f), e))
    for v in (alpha, beta):
        plus, minus = _add([1, v]), _add([1, _mul([-1, v])])
        n = min(seen.get(plus, 0), seen.get(minus, 0))
        if n:
            seen[plus] -= n
            seen[minus] -= n
            seen[_add([1, _mul([-1, _pow(v, 2)])])] = n
    combos = [_pow(t, e) for t, e in seen.items() if e]
    return sign, combos + out


# ----------------------------------------------------------------------------- polynomials
@lru_cache(maxsize=4096)
def _poly_candidates(p, collect: bool = True):
    """Trees of a polynomial: factored, as is, and (``collect``) collected in each symbol with
    the coefficients factored or as is."""
    p = sp.expand(p)
    out = []
    if p.free_symbols:  # factored first: kappa (1 + beta) rather than kappa + beta kappa
        sign, facs = _factor_product(p)
        if len(facs) > 1 or (facs and facs[0].is_Pow) or sign.q != 1:
            out.append(_mul([sign] + facs))
    out.append(_tree(p))
    for s in sorted(p.free_symbols, key=_sym_key) if collect else ():
        coeffs = sp.Poly(p, s).all_coeffs()[::-1]
        if len(coeffs) > 1:
            out.append(_add([_mul([_best(_poly_candidates(c, False)), _pow(s, k)])
                             for k, c in enumerate(coeffs) if c != 0]))
    return out


def _splits(p, var, anchor):
    """Alternative decompositions [[(combination tree, coefficient)], ...] of p.

    Powers about var = anchor (p = sum_k combination^k c_k); for beta, a polynomial of degree
    one also as p(1) (1 + beta)/2 + p(-1) (1 - beta)/2 (values at the Pidduck and smooth points).
    """
    out = [_split(p, var, anchor)]
    if var == beta and sp.degree(p, beta) == 1:
        out.append([(_add([1, beta]), p.subs(beta, 1) / 2),
                    (_add([1, _mul([-1, beta])]), p.subs(beta, -1) / 2)])
    return out


def _split(p, var, anchor):
    """[(combination tree, coefficient)] of p = sum_k combination^k c_k about var = anchor."""
    p = sp.expand(p)
    if anchor == 0:
        return [(_pow(var, k), c) for k, c in enumerate(sp.Poly(p, var).all_coeffs()[::-1])
                if c != 0]
    if var == alpha and p.subs(alpha, -alpha).expand() == p:  # even: powers of 1 - alpha^2
        a_sym = sp.Dummy("A")
        q = sp.expand(p.subs(alpha, sp.sqrt(1 - a_sym)))
        combo = _add([1, _mul([-1, _pow(alpha, 2)])])
    else:
        a_sym = sp.Dummy("A")
        q = sp.expand(p.subs(var, anchor - a_sym))
        combo = _add([anchor, _mul([-1, var])])
    coeffs = sp.Poly(q, a_sym).all_coeffs()[::-1]
    return [(_pow(combo, k), c) for k, c in enumerate(coeffs) if c != 0]


# -------------------------------------------------------------------------- rational forms
@lru_cache(maxsize=4096)
def _structure_rational(expr, splits):
    expr = sp.cancel(sp.together(expr))
    num, den = sp.fraction(expr)
    if num == 0:
        return sp.Integer(0)
    sign_d, den_f = _factor_product(den)
    coeff, pairs = sp.factor_list(num)
    simple, big = sp.sympify(coeff) / sign_d, sp.Integer(1)
    for f, e in pairs:
        if sp.Poly(f, *sorted(f.free_symbols, key=_sym_key)).total_degree() <= 1 and \
                len(f.free_symbols) <= 2:
            simple *= f**e
        else:
            big *= f**e
    sign_n, pre_f = _factor_product(simple) if simple.free_symbols else (simple, [])
    den_tree = _mul(den_f)

    def frac(numer_factors):
        if den_tree == 1:
            return _mul(numer_factors)
        return _mul(numer_factors + [_pow(den_tree, -1)])

    if big == 1:
        return frac([sign_n] + pre_f)
    candidates = []  # splits first: on ties "2 abar + (d_t - 1) bbar" beats the plain sum
    for i, (var, anchor) in enumerate(splits):
        if var not in big.free_symbols:
            continue
        rest = splits[i + 1:]
        for parts in _splits(big, var, anchor):
            if len(parts) < 2:
                continue
            inner = _add([_mul([_structure_rational(c, rest), combo]) for combo, c in parts])
            candidates.append(frac([sign_n] + pre_f + [inner]))
            pre = sign_n * sp.Mul(*[f.doit() for f in pre_f]) / den_tree.doit()
            candidates.append(_add([_structure_rational(pre * c * combo.doit(), rest)
                                    for combo, c in parts]))
            candidates += _anchored(pre, parts, splits[i:])
        break
    candidates.append(frac([sign_n] + pre_f + [_best(_poly_candidates(big))]))
    return _best(candidates)


def _anchored(pre, parts, splits):
    """Candidate E(anchor) + c1 [combination + (E0 - E(anchor))/c1] of E = E0 + combination c1.

    The anchor is every remaining split variable at its anchor (elastic Pidduck point for
    alpha, beta): the form of thesis Eq. expr_theta_M for h_theta.
    """
    if len(parts) != 2 or parts[1][0].doit().is_polynomial(alpha) is False:
        return []
    (one, c0), (combo, c1) = parts
    if one != 1:
        return []
    e0, e1 = sp.cancel(pre * c0), sp.cancel(pre * c1)
    point = {v: a for v, a in splits}
    anchor = sp.cancel(e0.subs(point))
    if anchor == 0 or anchor.has(sp.zoo, sp.nan, sp.oo):
        return []
    rest = splits[1:]
    bracket = _add([combo, _structure_rational(sp.cancel((e0 - anchor) / e1), rest)])
    return [_add([_structure_rational(anchor, rest),
                  _mul([_structure_rational(e1, rest), bracket])])]


def _transcendental(f) -> bool:
    return f.has(sp.pi, sp.gamma) or (f.is_Pow and f.base.is_Number)


def _has_transcendental(expr) -> bool:
    return any(_transcendental(a) for a in sp.preorder_traversal(expr))


def _structure_expr(expr, splits):
    if _has_transcendental(expr):
        pulled = sp.factor_terms(sp.expand(expr))
        if pulled.is_Add:  # no common transcendental factor: term by term
            return _add([_structure_expr(t, splits) if t != expr else _tree(t)
                         for t in sorted(pulled.args, key=_term_key)])
        expr = pulled
    consts = [f for f in sp.Mul.make_args(expr) if _transcendental(f)]
    if not consts:
        if not expr.is_rational_function(*expr.free_symbols):  # e.g. h + sqrt(h^2 + d_t/d_r)
            if expr.is_Add:
                return _add([_structure_expr(t, splits) for t in sorted(expr.args,
                                                                          key=_term_key)])
            if expr.is_Mul:
                return _mul([_structure_expr(f, splits) for f in expr.args])
            if expr.is_Pow:
                return _pow(_structure_expr(expr.base, splits), expr.exp)
            return expr.func(*[_structure_expr(a, splits) for a in expr.args])
        return _structure_rational(expr, splits)
    rational = sp.Mul(*[f for f in sp.Mul.make_args(expr) if not _transcendental(f)])
    if _has_transcendental(rational):  # constants left inside: no common prefactor
        return _tree(expr)
    tree = _structure_expr(rational, splits)
    num = [f for f in consts if not (f.is_Pow and f.exp.could_extract_minus_sign())]
    den = [f.base**-f.exp for f in consts if f not in num]
    const = _mul(num + ([_pow(_mul(den), -1)] if den else []))
    return _mul([const, tree])


def _with_reduced(expr, splits):
    """Candidate in the reduced coefficients abar, bbar (None if alpha or beta is absent)."""
    if not {alpha, beta} <= expr.free_symbols or expr.subs(alpha, -alpha) == expr:
        return None  # even in alpha: (1 - alpha^2) is the natural combination
    inv = {alpha: 2 * ABAR - 1, beta: 2 * BBAR * (1 + kappa) / kappa - 1}
    rewritten = expr.subs(inv)
    reduced_splits = tuple(s for s in splits if s[0] not in (alpha, beta)) + ((ABAR, 0),
                                                                              (BBAR, 0))
    tree = _structure_expr(rewritten, reduced_splits)
    names = tuple((s, _tree(_REDUCED[s])) for s in (ABAR, BBAR) if tree.has(s))
    return Structured(tree, names)


def structure_expression(expr, names: dict | None = None, splits=SPLIT_ORDER) -> Structured:
    """The structured (printed) form of a derived expression (uncached).

    Parameters
    ----------
    expr : sympy.Expr or sympy.Matrix
        A derived expression (a Matrix is structured entry by entry).
    names : dict, optional
        ``{symbol: derived sub-expression}`` to print by name (e.g. ``{H_THETA: h_theta}`` for
        theta_HCS, thesis Eq. expr_theta_M); each is structured itself and printed beside.
    splits : tuple of (symbol, anchor)
        Split variables in order (default :data:`SPLIT_ORDER`).

    Returns
    -------
    Structured
    """
    if isinstance(expr, sp.MatrixBase):
        return Structured(sp.ImmutableMatrix(expr.applyfunc(
            lambda e: _structure_expr(sp.sympify(e), splits))))
    named = []
    for sym, sub in (names or {}).items():  # exact nodes: the sub-expression and its square
        expr = expr.xreplace({sub: sym}).xreplace({sub**2: sym**2})
        if expr.has(sub) or not expr.has(sym):
            raise ValueError(f"names: {sym} does not name a sub-expression of the expression")
        named.append((sym, structure_expression(sub, splits=splits)))
    expr = sp.sympify(expr)
    main = _best([_structure_expr(expr, splits), _tree(expr)])  # never longer than derived
    inner = tuple(dict.fromkeys(n for _, s in named for n in s.names))  # each name once
    plain = Structured(main, tuple((sym, s.expr) for sym, s in named) + inner)
    reduced = _with_reduced(sp.sympify(expr), splits) if not names else None
    if reduced is not None and reduced.count_ops() < plain.count_ops():
        return reduced
    return plain


def structure_groups(rows, splits) -> Structured:
    terms = [_mul([_structure_expr(sp.sympify(coeff), splits), sym]) for sym, _, coeff in rows]
    return Structured(_add(terms), atoms=tuple((sym, mono) for sym, mono, _ in rows))



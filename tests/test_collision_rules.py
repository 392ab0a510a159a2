"""Collision rules, thesis Sec. "Collisional models": conservation, restitution, energy, Jacobian."""
import sympy as sp
import pytest

from kinetics_sym.derive.collision_rules import (cross, direct_collision, dot, energy_change,
                                                 restituting_collision)
from kinetics_sym.symbols import alpha, beta, kappa
from kinetics_sym.testing import assert_sym_equal


def _vars(dims):
    v1 = list(sp.symbols("v1x v1y v1z", real=True))
    v2 = list(sp.symbols("v2x v2y v2z", real=True))
    w1 = list(sp.symbols("w1x w1y w1z", real=True))
    w2 = list(sp.symbols("w2x w2y w2z", real=True))
    if dims == "HD":  # disks: planar velocities, spins normal to the plane
        v1[2] = v2[2] = w1[0] = w1[1] = w2[0] = w2[1] = sp.Integer(0)
    return v1, v2, w1, w2


def _sigma(dims):
    if dims == "HD":
        return [sp.Rational(3, 5), sp.Rational(4, 5), 0]
    return [sp.Rational(2, 7), sp.Rational(3, 7), sp.Rational(6, 7)]


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_linear_and_angular_momentum_about_contact(dims):
    v1, v2, w1, w2 = _vars(dims)
    s = _sigma(dims)
    v1p, v2p, w1p, w2p = direct_collision(v1, v2, w1, w2, s)
    i_mom = kappa / 4
    for k in range(3):
        assert_sym_equal(v1p[k] + v2p[k], v1[k] + v2[k])
    # I w1 - (m sigma/2) s x v1 and I w2 + (m sigma/2) s x v2 are conserved, thesis Eq. (conservation)
    a1, a1p = cross(s, v1), cross(s, v1p)
    a2, a2p = cross(s, v2), cross(s, v2p)
    for k in range(3):
        assert_sym_equal(i_mom * w1p[k] - a1p[k] / 2, i_mom * w1[k] - a1[k] / 2)
        assert_sym_equal(i_mom * w2p[k] + a2p[k] / 2, i_mom * w2[k] + a2[k] / 2)


def _energy(v1, v2, w1, w2):
    """Kinetic energy of the pair, m = sigma = 1, I = kappa/4."""
    return (dot(v1, v1) + dot(v2, v2)) / 2 + kappa / 4 * (dot(w1, w1) + dot(w2, w2)) / 2


def _contact_velocity(v1, v2, w1, w2, s):
    v12 = [a - b for a, b in zip(v1, v2)]
    s12 = [(a + b) / 2 for a, b in zip(w1, w2)]
    return [a - b for a, b in zip(v12, cross(s, s12))]


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_normal_and_tangential_restitution(dims):
    v1, v2, w1, w2 = _vars(dims)
    s = _sigma(dims)
    post = direct_collision(v1, v2, w1, w2, s)
    g, gp = _contact_velocity(v1, v2, w1, w2, s), _contact_velocity(*post, s)
    assert_sym_equal(dot(s, gp), -alpha * dot(s, g))          # Eq. (CNR)
    for a, b in zip(cross(s, gp), cross(s, g)):
        assert_sym_equal(a, -beta * b)                         # Eq. (CTR)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_energy_change_per_collision(dims):
    v1, v2, w1, w2 = _vars(dims)
    s = _sigma(dims)
    v1p, v2p, w1p, w2p = direct_collision(v1, v2, w1, w2, s)
    delta = _energy(v1p, v2p, w1p, w2p) - _energy(v1, v2, w1, w2)
    assert_sym_equal(delta, energy_change(v1, v2, w1, w2, s))
    assert all(sp.expand(delta.subs(pt)) <= 0 for pt in _random_points(v1 + v2 + w1 + w2))


def _random_points(syms, n=5):
    import random
    rng = random.Random(1)
    free = [x for x in syms if x != 0] + [alpha, beta, kappa]
    return [{x: sp.Rational(rng.randint(-300, 300), 100) if x not in (alpha, beta, kappa) else
             sp.Rational(rng.randint(1, 99), 100) for x in free} for _ in range(n)]


def test_printed_energy_formula_has_a_factor_two_misprint():
    """Thesis Eq. (conservation_energy_IRHS) as printed (oracle) uses s x (s x v12 + 2 S12).

    The rules themselves give s x (s x v12 + S12) with S12 = sigma (w1+w2)/2 (Eq. ggab); the
    printed form is only right with S12 -> S12/2. Recorded in docs/discrepancies.md.
    """
    v1, v2, w1, w2 = _vars("HS")
    s = _sigma("HS")
    v1p, v2p, w1p, w2p = direct_collision(v1, v2, w1, w2, s)
    delta = _energy(v1p, v2p, w1p, w2p) - _energy(v1, v2, w1, w2)
    v12 = [a - b for a, b in zip(v1, v2)]
    s12 = [(a + b) / 2 for a, b in zip(w1, w2)]

    def printed(scale):
        inner = [a + scale * 2 * b for a, b in zip(cross(s, v12), s12)]
        outer = cross(s, inner)
        return (-(1 - alpha**2) / 4 * dot(s, v12) ** 2
                - kappa / (1 + kappa) * (1 - beta**2) / 4 * dot(outer, outer))

    assert sp.expand(delta - printed(1)) != 0
    assert_sym_equal(delta, printed(sp.Rational(1, 2)))


@pytest.mark.parametrize("dims,d_t,d_r", [("HD", 2, 1), ("HS", 3, 3)])
def test_jacobian_and_inverse(dims, d_t, d_r):
    v1, v2, w1, w2 = _vars(dims)
    s = _sigma(dims)
    post = direct_collision(v1, v2, w1, w2, s)
    flat_old = v1 + v2 + w1 + w2
    old = [x for x in flat_old if x != 0]
    new = [n for n, o in zip([x for vec in post for x in vec], flat_old) if o != 0]
    det = sp.Matrix(new).jacobian(old).to_DM().det().as_expr()
    # |J| = alpha |beta|^(2 d_r/d_t): compare squares, the sign is an orientation
    assert_sym_equal(det**2, alpha**2 * beta ** sp.Rational(4 * d_r, d_t))
    back = restituting_collision(*post, s)
    for vec, orig in zip(back, (v1, v2, w1, w2)):
        for a, b in zip(vec, orig):
            assert_sym_equal(a, b)


def test_limits_are_parameter_values():
    """EHS, IHS and Pidduck are alpha/beta values of the same rules."""
    v1, v2, w1, w2 = _vars("HS")
    s = _sigma("HS")
    dE = energy_change(v1, v2, w1, w2, s)
    assert dE.subs({alpha: 1, beta: -1}) == 0                       # elastic smooth
    assert sp.expand(dE.subs({alpha: 1, beta: 1})) == 0             # Pidduck
    smooth = direct_collision(v1, v2, w1, w2, s)
    for a, b in zip(smooth[2], w1):                                  # IHS: spins untouched
        assert sp.simplify(a.subs(beta, -1) - b) == 0

"""DSMC collision kernel: wave batching equals the per-pair loop; conservation laws; bound."""
import numpy as np
import pytest

from kinetics_sym.dsmc.collisions import (CollisionModel, ParticleState, collide_pairs_loop,
                                          collide_step)


def _state(d_t, d_r, rough, n=3000, seed=0):
    rng = np.random.default_rng(seed)
    v = rng.standard_normal((d_t, n))
    v -= v.mean(axis=1, keepdims=True)
    w = rng.standard_normal((d_r, n)) if rough else None
    return v, w


@pytest.mark.parametrize("dims", [(2, 1), (3, 3)])
@pytest.mark.parametrize("beta", [-1.0, 0.3])
def test_waves_equal_sequential_loop(dims, beta):
    """A vectorised step gives the sequential per-pair result with the same random numbers."""
    d_t, d_r = dims
    v, w = _state(d_t, d_r, beta != -1.0)
    model = CollisionModel(d_t, d_r, 0.7, beta, 0.4)
    a = ParticleState(v.copy(), None if w is None else w.copy())
    b = ParticleState(v.copy(), None if w is None else w.copy())
    ra, rb = np.random.default_rng(9), np.random.default_rng(9)
    total = 0
    for _ in range(10):
        # large steps (many conflicts -> several waves)
        acc_a = collide_step(model, a, ra, 1500)
        acc_b = collide_pairs_loop(model, b, rb, 1500)
        assert acc_a == acc_b
        total += acc_a[0]
    assert total > 500
    np.testing.assert_allclose(a.v, b.v, rtol=0, atol=1e-13)
    if w is not None:
        np.testing.assert_allclose(a.w, b.w, rtol=0, atol=1e-13)
    assert a.v_max == pytest.approx(b.v_max, abs=1e-13)


def _energy(st, kappa):
    e = 0.5 * np.sum(st.v ** 2)
    if st.w is not None:
        e += 0.5 * 0.25 * kappa * np.sum(st.w ** 2)
    return e


@pytest.mark.parametrize("dims", [(2, 1), (3, 3)])
@pytest.mark.parametrize("beta", [1.0, -1.0])
def test_pidduck_and_elastic_smooth_conserve_energy_and_momentum(dims, beta):
    """alpha = 1 with |beta| = 1 conserves energy (thesis Eq. conservation_energy_IRHS)."""
    d_t, d_r = dims
    v, w = _state(d_t, d_r, beta != -1.0, n=5000)
    model = CollisionModel(d_t, d_r, 1.0, beta, 0.5)
    st = ParticleState(v, w)
    e0, p0 = _energy(st, 0.5), st.v.sum(axis=1)
    rng = np.random.default_rng(1)
    n_acc = sum(collide_step(model, st, rng, 2000, flush=k % 3 == 0)[0] for k in range(40))
    collide_step(model, st, rng, 0, flush=True)
    assert n_acc > 5000
    assert abs(_energy(st, 0.5) / e0 - 1) < 1e-12
    np.testing.assert_allclose(st.v.sum(axis=1), p0, atol=1e-10)


def test_angular_momentum_about_contact_and_energy_loss():
    """One HS collision: energy loss -(1-a^2)/4 (s.v12)^2 - k/(1+k) (1-b^2)/4 |g_t|^2.

    g_t = v12 - (s.v12) s - s x S12 is the tangential contact velocity (thesis Eq. ggab). The
    printed Eq. conservation_energy_IRHS writes the bracket as s x (s x v12 + 2 S12), which equals
    |g_t|^2 only with S12 = (w1 + w2)/4; the direct computation here settles the convention.
    """
    alpha, beta, kappa = 0.7, 0.2, 0.4
    model = CollisionModel(3, 3, alpha, beta, kappa)
    rng = np.random.default_rng(3)
    v, w = rng.standard_normal((3, 2)), rng.standard_normal((3, 2))
    st = ParticleState(v.copy(), w.copy())
    sig = rng.standard_normal(3)
    sig /= np.linalg.norm(sig)
    from kinetics_sym.dsmc.collisions import _collide
    v1, v2 = v[:, [0]].copy(), v[:, [1]].copy()
    vn = np.array([sig @ (v[:, 0] - v[:, 1])])
    s = sig[:, None] * np.sign(vn)
    _collide(model, st, np.array([0]), np.array([1]), sig[:, None].copy(), vn, v1, v2)
    sg = s[:, 0]
    v12 = v[:, 0] - v[:, 1]
    s12 = 0.5 * (w[:, 0] + w[:, 1])
    inertia = kappa / 4
    de = (0.5 * np.sum(st.v ** 2) + 0.5 * inertia * np.sum(st.w ** 2)
          - 0.5 * np.sum(v ** 2) - 0.5 * inertia * np.sum(w ** 2))
    expect = (-(1 - alpha ** 2) / 4 * (sg @ v12) ** 2
              - kappa / (1 + kappa) * (1 - beta ** 2) / 4
              * np.sum((v12 - (sg @ v12) * sg - np.cross(sg, s12)) ** 2))
    assert de == pytest.approx(expect, rel=1e-12)
    # angular momentum about the contact point: I w1 - (1/2) sigma x v1 conserved
    lhs = inertia * st.w[:, 0] - 0.5 * np.cross(sg, st.v[:, 0])
    rhs = inertia * w[:, 0] - 0.5 * np.cross(sg, v[:, 0])
    np.testing.assert_allclose(lhs, rhs, atol=1e-14)


def test_bound_is_never_violated_in_cooling_gas():
    """B = 2 v_max >= |v1| + |v2| >= |v12.sigma| holds with incremental v_max updates."""
    v, w = _state(3, 3, True, n=20000)
    model = CollisionModel(3, 3, 0.5, 0.0, 0.4)
    st = ParticleState(v, w)
    rng = np.random.default_rng(5)
    viol = 0
    for _ in range(200):
        viol += collide_step(model, st, rng, 2000, flush=False)[1]
    assert viol == 0
    assert st.v_max >= np.sqrt((st.v ** 2).sum(axis=0)).max() - 1e-12


@pytest.mark.parametrize("d_t", [2, 3])
def test_sigma_is_uniform_on_the_half_space(d_t):
    """One uniform per event gives sigma uniform on the half circle / hemisphere y >= 0."""
    from kinetics_sym.dsmc.collisions import _sigma
    n = 400000
    sig = _sigma(np.random.default_rng(2).random(n), d_t)
    np.testing.assert_allclose((sig ** 2).sum(axis=0), 1.0, atol=1e-12)
    assert (sig[1] >= 0).all()
    tol = 5 / np.sqrt(n)
    second = np.einsum("in,jn->ij", sig, sig) / n
    np.testing.assert_allclose(second, np.eye(d_t) / d_t, atol=tol)
    mean_y = 2 / np.pi if d_t == 2 else 0.5  # <|y|> on the full circle / sphere
    assert abs(sig[1].mean() - mean_y) < tol
    for c in range(d_t):
        if c != 1:
            assert abs(sig[c].mean()) < tol

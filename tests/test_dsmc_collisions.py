"""DSMC collision kernel: wave batching equals the per-pair loop; conservation laws; bound."""
import numpy as np
import pytest

from kinetics_sym.dsmc.collisions import CollisionModel, ParticleState, collide_step, refresh_bound
from kinetics_sym.dsmc.collisions_loop import collide_pairs_loop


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
    vn = np.array([sig @ (v[:, 0] - v[:, 1])])
    s = sig[:, None] * np.sign(vn)
    _collide(model, st, np.array([0]), np.array([1]), sig[:, None].copy(), vn)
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
    """|v1| + |v2| >= |v12| holds for every pair test; v_max is tracked incrementally."""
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
def test_sigma_follows_the_collision_kernel(d_t):
    """sigma_from_uniform samples Theta(g.s)(g.s) ds / (beta_1 |g|) (the Boltzmann kernel).

    Independent route: weighted averages over sigma uniform on the full circle/sphere,
    E_kernel[f] = <Theta(g.s)(g.s) f(s)> Omega/(beta_1 |g|), for several test functions.
    """
    from kinetics_sym.dsmc.collisions import SIGMA_NORM, sigma_from_uniform
    rng = np.random.default_rng(2)
    n = 400000
    g = np.tile(rng.standard_normal((d_t, 1)) * 2.0, (1, n))
    gn = np.sqrt((g ** 2).sum(axis=0))
    sig, vn = sigma_from_uniform(g, gn, rng.random(n), d_t)
    np.testing.assert_allclose((sig ** 2).sum(axis=0), 1.0, atol=1e-12)
    np.testing.assert_allclose(vn, (sig * g).sum(axis=0), rtol=0, atol=1e-13 * gn[0])
    assert (vn > 0).all()
    u = rng.standard_normal((d_t, n))
    u /= np.sqrt((u ** 2).sum(axis=0))
    un = (u * g).sum(axis=0)
    weight = np.where(un > 0, un, 0.0)
    omega = 2 * np.pi if d_t == 2 else 4 * np.pi
    e = np.eye(d_t)[0]
    tests = [lambda s_: (s_ * g).sum(axis=0) / gn, lambda s_: ((s_ * g).sum(axis=0) / gn) ** 3,
             lambda s_: s_[0], lambda s_: s_[0] * s_[-1], lambda s_: (s_.T @ e) ** 2]
    for f in tests:
        got = f(sig).mean()
        ref_samples = weight * f(u) * omega / (SIGMA_NORM[d_t] * gn)
        ref, err = ref_samples.mean(), ref_samples.std() / np.sqrt(n)
        assert abs(got - ref) < 5 * err + 5 * f(sig).std() / np.sqrt(n)


@pytest.mark.parametrize("dims", [(2, 1), (3, 3)])
def test_leads_faster_than_the_scale_get_exact_extra_trials(dims):
    """With v_m forced far below max|v| the acceptance per event is still <|g|>/(2 v_m),
    within this test's resolution (about 0.8%, 1 SD).

    Elastic smooth gas (stationary Maxwellian); the expectation is the exact pair average
    <|v_i - v_j|> over all pairs of the state, independent of the thinning. The extra trials
    are not exact (docs/dsmc.md, Algorithm item 2): a long run of this setup (HD, 4000 steps)
    gives 0.9932 +- 0.0008 of the exact acceptance, a bias this test cannot resolve.
    """
    d_t, d_r = dims
    v, _ = _state(d_t, d_r, False, n=1500, seed=4)
    model = CollisionModel(d_t, d_r, 1.0, -1.0, 0.4)
    st = ParticleState(v, None)
    g = st.v[:, :, None] - st.v[:, None, :]
    mean_g = np.sqrt((g ** 2).sum(axis=0)).sum() / (st.N * (st.N - 1))
    rng = np.random.default_rng(11)
    st.scale_fraction = 0.35
    acc = events = vm_sum = 0
    for _ in range(150):
        refresh_bound(st)
        vm = st.scale_fraction * st.v_max
        n_acc = collide_step(model, st, rng, 400)[0]
        acc += n_acc
        events += 400
        vm_sum += 400 / vm
    assert st.extra_trials > 0.05 * acc
    expect = mean_g / 2 * vm_sum
    assert abs(acc - expect) < 5 * np.sqrt(expect)


@pytest.mark.parametrize("dims", [(2, 1), (3, 3)])
def test_heating_pidduck_gas_has_no_violations(dims):
    """Rotational energy flowing into translation (theta = 10 -> 1) raises speeds within steps.

    The old capped scheme counted violations here; extra trials make every test a true bound.
    """
    d_t, d_r = dims
    rng = np.random.default_rng(6)
    v = rng.standard_normal((d_t, 5000))
    w = rng.standard_normal((d_r, 5000)) * np.sqrt(10 * 4 / 0.5)
    model = CollisionModel(d_t, d_r, 1.0, 1.0, 0.5)
    st = ParticleState(v, w)
    viol = sum(collide_step(model, st, rng, 2500, flush=False)[1] for _ in range(150))
    collide_step(model, st, rng, 0, flush=True)
    assert viol == 0
    assert st.v_max >= np.sqrt((st.v ** 2).sum(axis=0)).max() - 1e-12


def test_sigma_norm_is_the_derived_beta_1():
    """The DSMC kernel normalisation equals beta_1 integrated by SymPy (derive.tails.beta_1)."""
    import sympy as sp

    from kinetics_sym.derive.tails import beta_1
    from kinetics_sym.dsmc.collisions import SIGMA_NORM
    for d in (2, 3):
        assert SIGMA_NORM[d] == pytest.approx(float(sp.N(beta_1(d))), rel=1e-15)

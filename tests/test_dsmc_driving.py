"""Driven DSMC: the driving clock, exact sub-steps, Strang composition, resume and reproducibility.

Statistical checks use the SEM over 4 replicas and a window that excludes the competing value
(Euler-Ito instead of the exact Ornstein-Uhlenbeck step, no rotational bath, ...); each has a
negative control run with the competing scheme.
"""
import math

import numpy as np
import pytest

from kinetics_sym.dsmc import driving as drv
from kinetics_sym.dsmc import parse_scene, run_scene
from kinetics_sym.dsmc import protocols
from kinetics_sym.dsmc.engine import Branch
from kinetics_sym.dsmc.protocols import phases_for
from kinetics_sym.dsmc.scene import Driving


def _raw(driving, alpha=0.9, beta=-1.0, N=2000, time=6.0, every_t=0.5, replicas=1, seed=1,
         record=("T",), initial=None, steady_from_t=None, dt_drive=None, **run):
    obs = {"record": list(record), "every_t": every_t}
    if steady_from_t is not None:
        obs["steady_from_t"] = steady_from_t
    run = {"N": N, "time": time, "seed": seed, "replicas": replicas, **run}
    if dt_drive is not None:
        run["dt_drive"] = dt_drive
    return {"particles": {"dims": "HD", "kappa": 0.5}, "collisions": {"alpha": alpha, "beta": beta},
            "driving": driving, "initial": initial or {"type": "maxwellian", "T": 1.0},
            "run": run, "observables": obs}


def _branch(raw):
    sc = parse_scene(raw)
    br = Branch(sc, np.random.default_rng(sc.seed), phases_for(sc))
    br.run()
    return sc, br


@pytest.mark.parametrize("beta,eps,rate", [(-1.0, 0.0, 0.5), (1.0, 0.5, 1.0 / 3.0)])
def test_white_noise_heats_an_elastic_gas_at_the_exact_rate(beta, eps, rate):
    """Energy-conserving collisions (alpha = 1, beta = -1 or 1): dT/dt = d_t/(2(d_t + d_r))
    (1 for smooth) x T_wn nu_wn exactly (thesis Eq. BFPE_epsilon_ST), on the driving clock and
    through the Strang sub-steps; the zero-sum kicks keep the total momentum at zero."""
    T0, t_end = 0.5, 4.0
    raw = _raw({"type": "splitting", "T_wn": 1.0, "eps": eps}, alpha=1.0, beta=beta, N=20000,
               time=t_end, every_t=1.0, dt_drive=0.3,
               record=("T",) if beta == -1 else ("T", "theta"),
               initial={"type": "maxwellian", "T": T0, "theta": 1.0})
    sc, br = _branch(raw)
    T = np.array([r["T"] for r in br.records])
    t = np.array([r["t"] for r in br.records])
    np.testing.assert_allclose(t, np.arange(len(t)) * 1.0, atol=1e-3)
    # one dt_drive/2 sub-step too many or too few per record would shift T by >= 0.075
    np.testing.assert_allclose(T, T0 + rate * t, atol=0.03)
    assert np.abs(br.state.v.mean(axis=1)).max() < 1e-12
    assert br.violations == 0


def test_linear_drag_step_is_exact_ou_not_euler(tmp_path, monkeypatch):
    """Elastic smooth disks in a linear bath: T_st = T_b for any driving step with the exact
    OU update; Euler-Ito gives T_b/(1 - xi0 h/2) for sub-steps h (records every stage here, so
    every sub-step is a Strang half-step, h = 0.25: +14%). Negative control: the same window
    rejects an Euler-Ito drag patched into the engine."""
    raw = _raw({"type": "langevin", "xi0": 1.0, "T_b": 1.0}, alpha=1.0, N=3000, time=8.0,
               dt_drive=0.5, steady_from_t=3.0, replicas=4, record=("T", "a2"),
               initial={"type": "maxwellian", "T": 0.6})
    st = run_scene(parse_scene(raw), tmp_path / "ou", progress=False)["steady"]["T"]
    euler = 1.0 / (1.0 - 0.25 / 2)
    win = 4 * st["sem"] + 1e-3
    assert abs(st["mean"] - 1.0) < win < abs(euler - 1.0) / 2, st

    def euler_drive(d, v, w, dt, rng, *a, scale=1.0):
        v *= 1.0 - d.xi0 * dt
        v += math.sqrt(2.0 * d.T_b * d.xi0 * dt) * rng.standard_normal(v.shape)

    monkeypatch.setattr("kinetics_sym.dsmc.engine.apply_driving", euler_drive)
    neg = run_scene(parse_scene(raw), tmp_path / "eu", progress=False)["steady"]["T"]
    assert abs(neg["mean"] - 1.0) > 4 * neg["sem"] + 1e-3, neg
    assert neg["mean"] == pytest.approx(euler, rel=0.03)


def _bath_alone(step, h, gamma, n=30000, t_end=10.0, seed=3):
    """Stationary T of the quadratic-drag bath alone (no collisions), xi0 = T_b = 1, d = 2."""
    rng = np.random.default_rng(seed)
    v = rng.standard_normal((2, n))
    acc = []
    for k in range(int(t_end / h)):
        step(v, h, gamma, rng.standard_normal(v.shape))
        if k * h > 2.0:
            acc.append(np.einsum("ij,ij->", v, v) / (2 * n))
    return float(np.mean(acc))


def test_quadratic_drag_integrator_bias_against_euler_ito():
    """Bath alone (Maxwellian at T_b exactly stationary, thesis Eq. FDT_NLD): the integrator's
    stationary T bias is QUADRATIC_BIAS_COEF gamma xi0 h (+0.65% at gamma = 0.1, h = 0.1), a
    quarter of Euler-Ito's +2.8% at the same step (negative control); the SEM of T here is
    about 0.1%."""
    gamma, h = 0.1, 0.1

    def ours(v, h, g, y):
        drv.quadratic_drag_step(v, h, 1.0, g, 1.0, y)

    def euler(v, h, g, y):
        v2 = np.einsum("ij,ij->j", v, v)
        chi = np.sqrt(2.0 * (1.0 + g * v2) * h)
        v *= 1.0 - (1.0 - 2.0 * g + g * v2) * h
        v += chi * y

    bias = _bath_alone(ours, h, gamma) - 1.0
    assert bias == pytest.approx(drv.QUADRATIC_BIAS_COEF * gamma * h, abs=0.004), bias
    eu = _bath_alone(euler, h, gamma) - 1.0
    assert eu > 0.02 and eu > 3 * bias, (eu, bias)
    # the sub-step rule keeps the bath-alone bias below the target
    n = drv.quadratic_substeps(0.2, 1.0, 0.1)
    assert drv.QUADRATIC_BIAS_COEF * 0.1 * 0.2 / n <= drv.QUADRATIC_BIAS_TARGET
    # gamma = 0: the step is the exact OU transition
    rng = np.random.default_rng(0)
    v = rng.standard_normal((2, 5))
    y = rng.standard_normal((2, 5))
    w = v.copy()
    drv.quadratic_drag_step(w, 0.3, 0.7, 0.0, 1.0, y)
    np.testing.assert_allclose(w, v * math.exp(-0.21) + math.sqrt(-math.expm1(-0.42)) * y,
                               rtol=1e-12)


def test_rotational_bath_is_a_scene_option():
    """Nearly smooth disks (beta = -0.999: rotations barely couple to translations) started at
    theta = 3: with ``rotational_bath = true`` T_r relaxes to T_b as e^(-2 xi0 t) (exact OU on w);
    without it (the default, negative control) T_r stays at its initial value."""
    base = {"type": "langevin", "xi0": 1.0, "T_b": 1.0}
    ini = {"type": "maxwellian", "T": 1.0, "theta": 3.0}
    kw = dict(alpha=1.0, beta=-0.999, N=10000, time=3.0, every_t=1.0, record=("T_r", "theta"),
              initial=ini)
    _, on = _branch(_raw({**base, "rotational_bath": True}, **kw))
    _, off = _branch(_raw(base, **kw))
    tr0 = on.records[0]["T_r"]
    for r in on.records[1:]:
        expect = 1.0 + (tr0 - 1.0) * math.exp(-2.0 * r["t"])
        assert r["T_r"] == pytest.approx(expect, abs=0.06), (r, expect)
    assert off.records[-1]["T_r"] == pytest.approx(tr0, rel=0.05)  # T_r untouched by the bath
    assert Driving().rotational_bath is False


def test_driven_scene_reproducible_for_any_worker_count(tmp_path):
    raw = _raw({"type": "splitting", "T_wn": 1.0, "eps": 0.5}, beta=0.0, N=1500, time=3.0,
               replicas=2, record=("T", "theta", "a20"))
    out = {}
    for w in (1, 2):
        raw["run"]["workers"] = w
        run_scene(parse_scene(raw), tmp_path / f"w{w}", progress=False)
        out[w] = (tmp_path / f"w{w}" / "timeseries.csv").read_bytes()
    assert out[1] == out[2]
    raw["run"]["seed"] = 2
    run_scene(parse_scene(raw), tmp_path / "other", progress=False)
    assert (tmp_path / "other" / "timeseries.csv").read_bytes() != out[1]


def test_driven_run_resumes_bit_for_bit(tmp_path, monkeypatch):
    """A driven run interrupted after its third checkpoint and resumed writes the same bytes."""
    raw = _raw({"type": "langevin", "xi0": 1.0, "gamma": 0.1}, alpha=0.8, N=2000, time=4.0,
               record=("T", "a2"), checkpoint_every=1e-9)
    run_scene(parse_scene(raw), tmp_path / "ref", progress=False)
    real, calls = protocols.save_checkpoint, [0]

    def crash_after_third(*a, **k):
        real(*a, **k)
        calls[0] += 1
        if calls[0] == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(protocols, "save_checkpoint", crash_after_third)
    with pytest.raises(KeyboardInterrupt):
        run_scene(parse_scene(raw), tmp_path / "cut", progress=False)
    monkeypatch.setattr(protocols, "save_checkpoint", real)
    assert not (tmp_path / "cut" / "summary.json").exists()
    run_scene(parse_scene(raw), tmp_path / "cut", resume=True, progress=False)
    assert (tmp_path / "ref/timeseries.csv").read_bytes() == (tmp_path /
                                                               "cut/timeseries.csv").read_bytes()


def test_hot_kicks_never_violate_the_pair_bound():
    """Strong heating in few large driving steps (T from 0.05 to about 1): speeds are refreshed
    after each driving sub-step only, and no pair test ever exceeds its bound."""
    raw = _raw({"type": "splitting", "T_wn": 1.0, "eps": 0.3}, alpha=0.7, beta=0.5, N=3000,
               time=6.0, dt_drive=1.0, every_t=2.0, record=("T", "theta"),
               initial={"type": "maxwellian", "T": 0.05, "theta": 1.0})
    _, br = _branch(raw)
    assert br.violations == 0
    assert br.records[-1]["T"] > 10 * br.records[0]["T"]


def test_records_on_an_s_grid_in_a_driven_phase():
    """Stages are aimed at s targets with the measured ds/dt: records land just past them."""
    raw = _raw({"type": "splitting", "T_wn": 1.0}, N=3000, time=1.0)
    raw["run"].pop("time")
    raw["run"]["collisions_per_particle"] = 3.0
    raw["observables"] = {"record": ["T"], "every": 0.5}
    _, br = _branch(raw)
    s = np.array([r["s"] for r in br.records])
    grid = np.arange(len(s)) * 0.5
    assert len(s) == 7 and np.all(s >= grid - 1e-12) and np.all(s - grid < 0.02), s


def test_langevin_quench_into_free_cooling_removes_the_mean_velocity():
    """A bath does not conserve momentum; free cooling removes the common drift at every
    rescale (before every record), so the rescaling does not amplify it. Control: at the end of
    the Langevin preparation the mean velocity is of order sqrt(T_b/N) relative to the thermal
    one, so there is something to remove."""
    raw = _raw({"type": "none"}, alpha=0.9, N=2000, time=2.0, record=("T",))
    raw["protocol"] = {"type": "mpemba", "prepare_time": 2.0,
                       "A": {"type": "langevin", "xi0": 1.0, "T_b": 2.0},
                       "B": {"type": "langevin", "xi0": 1.0, "T_b": 1.0}}
    sc = parse_scene(raw)

    def mean_velocity(phases):
        br = Branch(sc, np.random.default_rng(3), phases, "A")
        br.run()
        v = br.state.v
        return np.abs(v.mean(axis=1)).max() / math.sqrt(np.mean(v * v))

    phases = phases_for(sc, "A")
    assert len(phases) == 2
    assert mean_velocity(phases[:1]) > 1e-3     # after the bath alone
    assert mean_velocity(phases) < 1e-12        # after the quench into free cooling


def test_default_step_rule():
    assert drv.default_dt_drive(Driving("splitting")) == drv.DT_DRIVE_SPLITTING
    fast = Driving("langevin", xi0=2.0, gamma=0.0, T_b=1.0)
    assert drv.default_dt_drive(fast) == pytest.approx(drv.XI_DT_DRIVE / 2.0)
    assert drv.default_dt_drive(Driving("langevin", xi0=0.2)) == drv.DT_DRIVE_SPLITTING

"""DSMC scenes: contract keys, validation messages, and effects assembled on demand."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kinetics_sym.dsmc import load_scene, parse_scene
from kinetics_sym.dsmc.driving import apply_driving
from kinetics_sym.dsmc.engine import Branch
from kinetics_sym.dsmc.protocols import phases_for
from kinetics_sym.dsmc.scene import Driving

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenes"


def test_contract_scene_loads():
    sc = load_scene(DOCS / "free_cooling_hd.toml")
    assert (sc.dims, sc.kappa, sc.alpha, sc.beta, sc.N) == ("HD", 0.5, 0.9, 0.0, 100000)
    assert sc.record == ["T", "theta", "a20", "a02", "a11"]
    assert sc.every == 0.5 and sc.steady_from == 10 and sc.driving.type == "none"


@pytest.mark.parametrize("name", sorted(p.name for p in DOCS.glob("*.toml")))
def test_all_example_scenes_validate(name):
    load_scene(DOCS / name)


@pytest.mark.parametrize("raw,words", [
    ({"collisions": {"alpha": 1.5}}, ["alpha", "1.5", "[0, 1]"]),
    ({"collisions": {"beta": -2}}, ["beta", "-2", "[-1, 1]"]),
    ({"particles": {"kappa": 0.8, "dims": "HS"}}, ["kappa", "0.8", "0.666667"]),
    ({"particles": {"dims": "HX"}}, ["dims", "HX", "HD, HS"]),
    ({"driving": {"type": "splitting", "eps": 1.2}}, ["eps", "1.2", "[0, 1]"]),
    ({"driving": {"type": "langevin", "xi0": -1}}, ["xi0", "-1", "(0, inf)"]),
    ({"driving": {"type": "heat"}}, ["driving.type", "heat", "splitting"]),
    ({"run": {"N": 1.5, "collisions_per_particle": 1}}, ["N", "1.5", "integers"]),
    ({"run": {"batch_prob": 0.9, "collisions_per_particle": 1}},
     ["batch_prob", "0.9", "(0, 0.5]"]),
    ({"run": {"dt_drive": 2.0, "collisions_per_particle": 1}}, ["run.dt_drive", "2.0", "(0, 1]"]),
    ({"run": {"collision_prob": 0.02, "collisions_per_particle": 1}},
     ["run.collision_prob", "0.02", "run.dt_drive"]),
    ({"driving": {"type": "langevin", "rotational_bath": 1}},
     ["driving.rotational_bath", "1", "true, false"]),
    ({"collisions": {"beta": -1.0}, "driving": {"type": "langevin", "rotational_bath": True}},
     ["rotational_bath", "smooth", "false"]),
    ({"run": {"batch_prob": 0.0, "collisions_per_particle": 1}},
     ["batch_prob", "0.0", "(0, 0.5]"]),
    ({"observables": {"record": ["T", "foo"]}}, ["foo", "allowed"]),
    ({"collisions": {"beta": -1}, "observables": {"record": ["theta"]}}, ["theta", "smooth"]),
    ({"initial": {"type": "gamma", "a2": -0.6}}, ["a2", "-0.6"]),
])
def test_bad_input_names_parameter_value_and_range(raw, words):
    raw.setdefault("run", {}).setdefault("collisions_per_particle", 1)
    with pytest.raises(ValueError) as exc:
        parse_scene(raw)
    for w in words:
        assert w in str(exc.value)


def test_cli_rejects_bad_scene_with_exit_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[collisions]\nalpha = 2.0\n[run]\ncollisions_per_particle = 1\n')
    r = subprocess.run([sys.executable, "-m", "kinetics_sym.cli.main", "dsmc", str(bad),
                        "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert r.returncode == 2
    assert "alpha=2.0" in r.stderr and "[0, 1]" in r.stderr


def _branch(raw):
    raw.setdefault("run", {}).update({"N": 500, "collisions_per_particle": 1})
    sc = parse_scene(raw)
    return Branch(sc, np.random.default_rng(0), phases_for(sc), "")


def test_smooth_scene_carries_no_rotational_arrays():
    br = _branch({"collisions": {"beta": -1.0}, "observables": {"record": ["T", "a2"]}})
    assert br.state.w is None and br.model.smooth
    rough = _branch({"collisions": {"beta": 0.0}})
    assert rough.state.w.shape == (1, 500)


def test_undriven_scene_draws_no_noise():
    rng = np.random.default_rng(1)
    before = rng.bit_generator.state
    v = np.ones((2, 10))
    apply_driving(Driving("none"), v, None, 0.1, rng, 2, 1, 0.5)
    assert rng.bit_generator.state == before and np.all(v == 1)
    apply_driving(Driving("splitting"), v, None, 0.1, rng, 2, 1, 0.5)
    assert rng.bit_generator.state != before


def test_initial_state_has_zero_momentum_and_requested_temperatures():
    raw = {"initial": {"T": 2.0, "theta": 3.0}, "run": {"N": 20000,
                                                         "collisions_per_particle": 1}}
    sc = parse_scene(raw)
    br = Branch(sc, np.random.default_rng(3), phases_for(sc), "")
    np.testing.assert_allclose(br.state.v.sum(axis=1), 0, atol=1e-9)
    obs = br.record()
    assert obs["T"] == pytest.approx(2.0, rel=0.03) and obs["theta"] == pytest.approx(3.0,
                                                                                     rel=0.05)

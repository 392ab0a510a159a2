"""DSMC runs: output files, bit-for-bit reproducibility, resume after a kill, protocols."""
import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pandas as pd
import pytest

from kinetics_sym.dsmc import parse_scene, read_timeseries, run_scene

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenes"


def _small(name, **run):
    raw = tomllib.loads((DOCS / name).read_text())
    raw["run"].update(run)
    return raw


def test_contract_outputs(tmp_path):
    sc = parse_scene(_small("free_cooling_hd.toml", N=4000, collisions_per_particle=3))
    sc.steady_from = 1.0
    summary = run_scene(sc, tmp_path, progress=False)
    df = read_timeseries(tmp_path)
    assert list(df.columns) == ["s", "t", "T", "theta", "a20", "a02", "a11"]
    assert len(df) == 7 and df["s"].iloc[0] == 0 and df["t"].is_monotonic_increasing
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    for key in ("collisions_per_second", "wall_time_s", "bound_violations", "final", "steady",
                "scene"):
        assert key in on_disk
    assert on_disk["bound_violations"] == 0
    assert set(on_disk["steady"]["theta"]) >= {"mean", "sem"}
    assert summary["final"]["T"] == pytest.approx(df["T"].iloc[-1])
    # rescalings reconstruct T: all factors recorded, T decreasing
    assert (tmp_path / "rescalings.csv").exists() and df["T"].is_monotonic_decreasing


def test_bit_for_bit_reproducible(tmp_path):
    raw = _small("free_cooling_hs.toml", N=2000, collisions_per_particle=2, replicas=1)
    run_scene(parse_scene(raw), tmp_path / "a", progress=False)
    run_scene(parse_scene(raw), tmp_path / "b", progress=False)
    assert (tmp_path / "a/timeseries.csv").read_bytes() == (tmp_path /
                                                             "b/timeseries.csv").read_bytes()
    raw["run"]["seed"] = 99
    run_scene(parse_scene(raw), tmp_path / "c", progress=False)
    assert (tmp_path / "a/timeseries.csv").read_bytes() != (tmp_path /
                                                             "c/timeseries.csv").read_bytes()


def test_replicas_in_parallel_give_sem_columns(tmp_path):
    raw = _small("free_cooling_hd.toml", N=2000, collisions_per_particle=2, replicas=3)
    raw["observables"]["steady_from"] = 0.5
    summary = run_scene(parse_scene(raw), tmp_path, progress=False)
    df = read_timeseries(tmp_path)
    assert "theta_sem" in df.columns and (df["theta_sem"].iloc[1:] > 0).all()
    assert len(list((tmp_path / "replicas").glob("r*.csv"))) == 3
    one = pd.read_csv(tmp_path / "replicas/r001.csv")
    assert len(one) == len(df)
    assert summary["steady"]["theta"]["sem"] > 0


def _write_toml(path, raw):
    lines = []
    for sec, body in raw.items():
        lines.append(f"[{sec}]")
        for k, v in body.items():
            lines.append(f"{k} = {json.dumps(v)}")
    path.write_text("\n".join(lines) + "\n")


def test_killed_run_resumes_bit_for_bit(tmp_path):
    raw = _small("free_cooling_hd.toml", N=50000, collisions_per_particle=30,
                 checkpoint_every=0.2)
    raw["observables"]["every"] = 0.25
    scene = tmp_path / "scene.toml"
    _write_toml(scene, raw)
    cmd = [sys.executable, "-m", "kinetics_sym.cli.main", "dsmc", str(scene), "--quiet"]
    subprocess.run(cmd + ["--out", str(tmp_path / "ref")], check=True, capture_output=True)
    proc = subprocess.Popen(cmd + ["--out", str(tmp_path / "cut")], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    ckpt = tmp_path / "cut/checkpoints/r000.npz"
    t0 = time.time()
    while not ckpt.exists() and time.time() - t0 < 60:
        time.sleep(0.05)
    time.sleep(0.1)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "cut/summary.json").exists(), "run finished before the kill"
    r = subprocess.run(cmd + ["--out", str(tmp_path / "cut"), "--resume"], capture_output=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "ref/timeseries.csv").read_bytes() == (tmp_path /
                                                               "cut/timeseries.csv").read_bytes()


def test_kovacs_and_mpemba_protocols_run(tmp_path):
    kov = _small("kovacs.toml", N=2000, time=4)
    kov["protocol"]["at_t"] = 2.0
    kov["observables"]["every_t"] = 0.5
    run_scene(parse_scene(kov), tmp_path / "k", progress=False)
    df = read_timeseries(tmp_path / "k")
    assert df["t"].iloc[-1] == pytest.approx(4.0, abs=0.05) and len(df) == 9
    mp = _small("mpemba.toml", N=2000, time=2)
    mp["protocol"]["prepare_time"] = 3.0
    mp["observables"]["every_t"] = 0.5
    summ = run_scene(parse_scene(mp), tmp_path / "m", progress=False)
    df = read_timeseries(tmp_path / "m")
    assert set(df["branch"]) == {"A", "B"} and df["t"].min() == 0
    qa, qb = summ["quench_state"]["A"]["T"], summ["quench_state"]["B"]["T"]
    assert qa > qb > 1.0  # A prepared in the hotter bath


def test_initial_state_from_previous_run(tmp_path):
    raw = _small("free_cooling_hd.toml", N=3000, collisions_per_particle=3)
    run_scene(parse_scene(raw), tmp_path / "a", progress=False)
    raw2 = _small("free_cooling_hd.toml", N=3000, collisions_per_particle=1)
    raw2["initial"] = {"type": "file", "path": str(tmp_path / "a"), "T": 1.0, "theta": 0.5}
    run_scene(parse_scene(raw2), tmp_path / "b", progress=False)
    a = read_timeseries(tmp_path / "a")
    b = read_timeseries(tmp_path / "b")
    assert b["theta"].iloc[0] == pytest.approx(0.5, rel=1e-9)
    assert b["T"].iloc[0] == pytest.approx(1.0, rel=1e-9)
    # the cumulants of the previous state are kept
    assert b["a02"].iloc[0] == pytest.approx(a["a02"].iloc[-1], abs=1e-9)


def test_resume_refuses_a_different_scene(tmp_path):
    raw = _small("free_cooling_hd.toml", N=2000, collisions_per_particle=1)
    scene = tmp_path / "scene.toml"
    _write_toml(scene, raw)
    from kinetics_sym.dsmc import load_scene
    run_scene(load_scene(scene), tmp_path / "out", progress=False)
    raw["run"]["workers"] = 1  # does not change the results: allowed
    _write_toml(scene, raw)
    run_scene(load_scene(scene), tmp_path / "out", resume=True, progress=False)
    raw["collisions"]["alpha"] = 0.8
    _write_toml(scene, raw)
    with pytest.raises(ValueError, match="scene.toml"):
        run_scene(load_scene(scene), tmp_path / "out", resume=True, progress=False)


def test_histograms_have_replica_sem(tmp_path):
    raw = _small("free_cooling_hd.toml", N=2000, collisions_per_particle=1, replicas=2)
    raw["observables"]["record"] = ["T", "hist_c", "hist_w"]
    run_scene(parse_scene(raw), tmp_path, progress=False)
    h = pd.read_csv(tmp_path / "histograms.csv")
    assert {"pdf_final_sem", "pdf_steady_sem"} <= set(h.columns)
    bulk = h[(h["quantity"] == "hist_c") & (h["bin_lo"] > 0.3) & (h["bin_hi"] < 1.5)]
    sem = bulk["pdf_final_sem"]
    assert sem.notna().all() and (sem >= 0).all() and sem.mean() > 0
    assert (sem < bulk["pdf_final"]).all()


def test_progress_goes_through_tqdm_and_quiet_silences_it(tmp_path):
    """`kinetics-sym dsmc` reports progress on stderr (plain tqdm lines when piped) and
    nothing with --quiet."""
    raw = _small("splitting.toml", N=500, time=2, replicas=1)
    raw["observables"]["every_t"] = 0.5
    scene = tmp_path / "scene.toml"
    _write_toml(scene, raw)
    cmd = [sys.executable, "-m", "kinetics_sym.cli.main", "dsmc", str(scene), "--out"]
    env = {k: v for k, v in os.environ.items() if k != "KINETICS_SYM_QUIET"}
    loud = subprocess.run(cmd + [str(tmp_path / "a")], capture_output=True, text=True, env=env)
    quiet = subprocess.run(cmd + [str(tmp_path / "b"), "--quiet"], capture_output=True,
                           text=True, env=env)
    assert loud.returncode == quiet.returncode == 0, (loud.stderr, quiet.stderr)
    assert "dsmc" in loud.stderr and "5/5" in loud.stderr and "\r" not in loud.stderr
    assert quiet.stderr == ""

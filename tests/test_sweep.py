"""Sweeps: validation, expansion and seeds, per-point output, resume, failures, Dask = local."""
import copy
import json
import multiprocessing as mp
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from kinetics_sym.cli.main import main
from kinetics_sym.numeric import evaluate
from kinetics_sym.sweep import load_sweep, parse_sweep, point_dir, point_seed, run_sweep
from kinetics_sym.sweep import executors, point

ROOT = Path(__file__).resolve().parents[1]
QUICK = ROOT / "docs" / "sweeps" / "quick.toml"


def quick_raw(N=1000, s=4.0, **sweep) -> dict:
    """docs/sweeps/quick.toml at a smaller N and run length (cheap for the default suite)."""
    raw = tomllib.loads(QUICK.read_text())
    raw["scene"]["run"].update(N=N, collisions_per_particle=s)
    raw["scene"]["observables"]["steady_from"] = s / 2
    raw["sweep"].update(sweep)
    return raw


def write_toml(path: Path, raw: dict) -> Path:
    """Minimal TOML writer for the sweep dicts used here (tables, arrays of tables, scalars)."""
    def val(v):
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        return json.dumps(v)

    lines = []

    def table(prefix, d):
        flat = {k: v for k, v in d.items() if not (isinstance(v, dict) and not _inline(v))}
        lines.append(f"[{prefix}]")
        lines.extend(f"{k} = {val(v)}" for k, v in flat.items())
        for k, v in d.items():
            if isinstance(v, dict) and not _inline(v):
                table(f"{prefix}.{k}", v)

    for name, v in raw.items():
        if isinstance(v, list):
            for entry in v:
                lines.append(f"[[{name}]]")
                lines.extend(f"{k} = {val(x)}" for k, x in entry.items())
        else:
            table(name, v)
    path.write_text("\n".join(lines) + "\n")
    return path


def _inline(d: dict) -> bool:
    return "evaluate" in d


# --------------------------------------------------------------------------- validation
@pytest.mark.parametrize("edit, message", [
    (lambda r: r["axes"][0].update(key="collisions.alpah"), "does not change the scene"),
    (lambda r: r["axes"][0].update(key="collision.alpha"), "section one of"),
    (lambda r: r["axes"][0].update(key="run.seed"), "set by the sweep itself"),
    (lambda r: r["axes"][0].update(values=[0.7, 1.5]), "alpha=1.5 is out of range"),
    (lambda r: r["axes"][0].update(values=[0.7, 0.7]), "repeats a value"),
    (lambda r: r["axes"][0].update(linspace=[0, 1, 3]), "exactly one of values"),
    (lambda r: r["axes"][1].update(spread=2), "unknown key(s) in axes[1]"),
    (lambda r: r["sweep"].update(combine="cross"), "sweep.combine='cross' is not allowed"),
    (lambda r: r["sweep"].update(combine="zip") or r["axes"][1].update(values=[0, 0.2, 0.5]),
     "equal length"),
    (lambda r: r["theory"][0].update(quantity="theta_hsc"), "quantity='theta_hsc'"),
    (lambda r: r.update(axes=[]), "[[axes]] is required"),
    (lambda r: r["scene"].update(colisions={}), "unknown key(s) in [scene]"),
])
def test_bad_sweep_file_exits_2_with_one_line(tmp_path, capsys, edit, message):
    raw = quick_raw()
    edit(raw)
    with pytest.raises(ValueError) as err:
        parse_sweep(raw)
    assert message in str(err.value) and "\n" not in str(err.value)
    path = write_toml(tmp_path / "bad.toml", raw)
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]
    assert not (tmp_path / "o").exists()


def test_cli_rejects_bad_workers_and_missing_file(tmp_path, capsys):
    assert main(["sweep", str(QUICK), "--out", str(tmp_path), "--workers", "0"]) == 2
    assert main(["sweep", str(tmp_path / "none.toml"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "--workers='0' is out of range" in err[0] and "does not exist" in err[1]


# --------------------------------------------------------------------------- expansion, seeds
def test_expansion_product_zip_linspace_and_multi_key_axes():
    raw = quick_raw()
    raw["axes"] = [{"keys": ["particles.dims", "particles.kappa"],
                    "values": [["HD", 0.5], ["HS", 0.4]]},
                   {"key": "collisions.beta", "linspace": [-0.5, 0.5, 3]}]
    raw["theory"] = raw["theory"][:1]
    pts = parse_sweep(raw).points()
    assert [(p.scene["particles"]["dims"], p.scene["particles"]["kappa"],
             p.scene["collisions"]["beta"]) for p in pts] == [
        ("HD", 0.5, -0.5), ("HD", 0.5, 0.0), ("HD", 0.5, 0.5),
        ("HS", 0.4, -0.5), ("HS", 0.4, 0.0), ("HS", 0.4, 0.5)]
    # the evaluated initial theta is the MA HCS theta of each point
    for p in pts:
        sc = p.scene
        assert sc["initial"]["theta"] == evaluate("theta_hcs", sc["particles"]["dims"],
                                                  alpha=0.9, beta=sc["collisions"]["beta"],
                                                  kappa=sc["particles"]["kappa"])
    raw["sweep"]["combine"] = "zip"
    raw["axes"][1] = {"key": "collisions.beta", "values": [0.1, 0.2]}
    zipped = parse_sweep(raw).points()
    assert [(p.values["particles.dims"], p.values["collisions.beta"]) for p in zipped] == [
        ("HD", 0.1), ("HS", 0.2)]


def test_seeds_follow_the_point_key_not_the_order():
    raw = quick_raw()
    a = {p.key: p for p in parse_sweep(raw).points()}
    raw["axes"] = raw["axes"][::-1]
    raw["axes"][0]["values"] = raw["axes"][0]["values"][::-1]
    b = {p.key: p for p in parse_sweep(raw).points()}
    assert a.keys() == b.keys()
    assert all(a[k].seed == b[k].seed and a[k].hash == b[k].hash for k in a)
    assert len({p.seed for p in a.values()}) == len(a)            # distinct streams
    assert all(p.scene["run"]["seed"] == p.seed for p in a.values())
    raw["sweep"]["seed"] = 1
    assert all(p.seed != a[p.key].seed for p in parse_sweep(raw).points())
    assert point_seed(2026, next(iter(a))) == a[next(iter(a))].seed


# --------------------------------------------------------------------------- running
@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """quick.toml at N = 1000 run once, serially in this process."""
    out = tmp_path_factory.mktemp("quick")
    sweep = parse_sweep(quick_raw(), source=str(QUICK))
    return sweep, out, run_sweep(sweep, out, serial=True, quiet=True)


def test_quick_sweep_outputs_and_theory_columns(quick_run):
    sweep, out, res = quick_run
    table = res["table"]
    assert res["ran"] == 4 and res["failed"] == 0 and len(table) == 4
    assert (table["status"] == "ok").all()
    on_disk = pd.read_csv(out / "results.csv")
    assert list(on_disk["point"]) == list(table["point"])
    for _, row in table.iterrows():
        p = dict(dims="HD", alpha=row["alpha"], beta=row["beta"], kappa=0.5)
        assert row["theta_ma"] == evaluate("theta_hcs", approx="ma", **p)
        assert row["a20_sonine"] == evaluate("a20_hcs", approx="sonine", **p)
        pdir = next((out / "points").glob(f"alpha={row['alpha']:g},beta={row['beta']:g}-*"))
        summary = json.loads((pdir / "summary.json").read_text())
        assert row["theta_dsmc"] == summary["steady"]["theta"]["mean"]
        assert row["theta_dsmc_sem"] == summary["steady"]["theta"]["sem"] > 0
        assert summary["scene"]["seed"] == row["seed"]
        assert json.loads((pdir / "point.json").read_text())["status"] == "ok"
    assert (out / "figures" / "alpha__beta.png").stat().st_size > 10000


def test_rerun_skips_finished_points_and_redoes_a_partial_one(quick_run, tmp_path):
    sweep, out, first = quick_run
    work = tmp_path / "copy"
    import shutil

    shutil.copytree(out, work)
    points = sweep.points()
    again = run_sweep(sweep, work, serial=True, quiet=True, figures=False)
    assert again["ran"] == 0 and again["skipped"] == 4
    # a point interrupted before its point.json was written is run again, the others are not
    victim = point_dir(work, points[2])
    (victim / "point.json").unlink()
    stamps = {p.index: (point_dir(work, p) / "point.json").stat().st_mtime_ns
              for p in points if p.index != 2}
    resumed = run_sweep(sweep, work, serial=True, quiet=True, figures=False)
    assert resumed["ran"] == 1 and resumed["skipped"] == 3
    assert all((point_dir(work, p) / "point.json").stat().st_mtime_ns == stamps[p.index]
               for p in points if p.index != 2)
    cols = [c for c in first["table"].columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(resumed["table"][cols], first["table"][cols])


def test_killed_sweep_resumes_without_redoing_finished_points(tmp_path):
    """SIGKILL the whole `kinetics-sym sweep` process group after its first point, rerun."""
    raw = quick_raw(N=1500, s=6.0, replicas=2)
    path = write_toml(tmp_path / "sweep.toml", raw)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "kinetics_sym.cli.main", "sweep", str(path),
                             "--out", str(out), "--workers", "1", "--quiet", "--no-figures"],
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not list(out.glob("points/*/point.json")) and time.time() < deadline:
        assert proc.poll() is None, "the sweep ended before it could be interrupted"
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    finished = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("points/*/point.json")}
    assert 1 <= len(finished) < 4
    sweep = parse_sweep(raw, source=str(path))
    res = run_sweep(sweep, out, serial=True, quiet=True, figures=False)
    assert res["skipped"] == len(finished) and res["ran"] == 4 - len(finished)
    assert {p.parent.name: p.stat().st_mtime_ns
            for p in out.glob("points/*/point.json") if p.parent.name in finished} == finished
    fresh = run_sweep(sweep, tmp_path / "fresh", serial=True, quiet=True, figures=False)
    cols = [c for c in fresh["table"].columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(res["table"][cols], fresh["table"][cols])


def test_failed_point_is_recorded_and_the_sweep_goes_on(tmp_path, capsys):
    raw = quick_raw(N=500, s=2.0)
    raw["axes"] = [{"keys": ["initial.type", "initial.path"],
                    "values": [["maxwellian", ""], ["file", str(tmp_path / "missing.npz")]]}]
    raw["scene"]["initial"]["theta"] = 1.0
    path = write_toml(tmp_path / "sweep.toml", raw)
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--workers", "2",
                 "--quiet"]) == 1
    table = pd.read_csv(tmp_path / "o" / "results.csv")
    assert list(table["status"]) == ["ok", "failed"]
    assert "missing.npz" in table["error"].iloc[1]
    assert np.isfinite(table["theta_dsmc"].iloc[0]) and np.isnan(table["theta_dsmc"].iloc[1])
    assert "1 failed" in capsys.readouterr().out
    # the failed point is redone on a rerun, the finished one is not
    res = run_sweep(parse_sweep(raw), tmp_path / "o", serial=True, quiet=True, figures=False)
    assert res["skipped"] == 1 and res["ran"] == 1 and res["failed"] == 1


def _die(task):
    if task["dir"].endswith("die"):
        os._exit(3)
    return {"status": "ok", "error": "", "steady": {}, "theory": {}, "theory_errors": {},
            "summary": None, "wall_time_s": 0.0}


_die.__module__, _die.__qualname__ = "kinetics_sym.sweep.point", "run_point"


@pytest.mark.skipif(mp.get_start_method() != "fork", reason="patching needs forked workers")
def test_killed_worker_process_is_recorded_as_failed(monkeypatch):
    monkeypatch.setattr(point, "run_point", _die)
    tasks = {0: {"dir": "a"}, 1: {"dir": "die"}, 2: {"dir": "b"}}
    got = dict(executors.run_local(tasks, workers=1))
    assert got[1]["status"] == "failed" and "died" in got[1]["error"]
    assert got[0]["status"] == got[2]["status"] == "ok"


def test_quiet_sweep_prints_no_progress(tmp_path, capsys):
    raw = quick_raw()
    raw["axes"] = [{"key": "collisions.alpha", "values": [0.8]}]
    raw["theory"] = raw["theory"][:1]
    path = write_toml(tmp_path / "s.toml", raw)
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--quiet", "--workers",
                 "1", "--no-figures"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and "1 points (1 run" in cap.out


def test_evaluate_only_sweep_matches_one_vectorised_call(tmp_path):
    raw = {"sweep": {"name": "ma_grid"}, "params": {"dims": "HS", "kappa": 0.4},
           "axes": [{"key": "alpha", "linspace": [0.5, 1.0, 3]},
                    {"key": "beta", "values": [-0.5, 0.0, 1.0]}],
           "theory": [{"quantity": "theta_hcs", "approx": "ma"},
                      {"quantity": "gamma_w", "approx": "ma", "column": "gamma_w_gain",
                       "params": {"tail_model": "loss_gain"}}]}
    res = run_sweep(parse_sweep(raw), tmp_path, serial=True, quiet=True)
    t = res["table"]
    a, b = np.meshgrid([0.5, 0.75, 1.0], [-0.5, 0.0, 1.0], indexing="ij")
    want = evaluate("theta_hcs", "HS", alpha=a.ravel(), beta=b.ravel(), kappa=0.4)
    np.testing.assert_array_equal(t["theta_ma"].to_numpy(), want)
    assert t["gamma_w_gain"].iloc[0] == evaluate("gamma_w", "HS", alpha=0.5, beta=-0.5,
                                                 kappa=0.4, tail_model="loss_gain")
    assert (tmp_path / "figures" / "alpha__beta.png").exists()


def test_sweep_files_in_docs_validate():
    for path in sorted((ROOT / "docs" / "sweeps").glob("*.toml")):
        assert load_sweep(path).points()


# --------------------------------------------------------------------------- Dask
def test_dask_local_cluster_gives_the_local_numbers(quick_run, tmp_path):
    """Same sweep file, same seeds: a Dask LocalCluster reproduces the local results exactly."""
    pytest.importorskip("dask.distributed")
    sweep, _, local = quick_run
    res = run_sweep(sweep, tmp_path, scheduler="local", workers=2, quiet=True, figures=False)
    assert res["ran"] == 4 and res["failed"] == 0
    cols = [c for c in local["table"].columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(res["table"][cols], local["table"][cols], check_exact=True)


def test_scheduler_without_dask_is_a_clear_error(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "dask", None)
    raw = copy.deepcopy(quick_raw())
    path = write_toml(tmp_path / "s.toml", raw)
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--scheduler", "local",
                 "--quiet"]) == 2
    assert 'pip install -e ".[dask]"' in capsys.readouterr().err


# --------------------------------------------------------------------------- HCS validation
def test_hcs_validation_sweep_gives_the_validation_scenes_and_theory():
    """docs/sweeps/hcs_validation.toml expands to the scenes of validate_hcs.scene_for/run_for
    (up to the seed), and its theory columns equal the script's own theory (Sonine through
    numeric_sonine.hcs_state in one solve vs one evaluate call per quantity)."""
    sys.path.insert(0, str(ROOT / "derivations"))
    import validate_hcs as v

    from kinetics_sym.dsmc import parse_scene
    from kinetics_sym.sweep.theory import scene_params, theory_columns

    sweep = v.validation_sweep()
    pts = sweep.points()
    assert len(pts) == 2 * len(v.POINTS)
    assert {(p.scene["particles"]["dims"], p.scene["collisions"]["alpha"],
             p.scene["collisions"]["beta"]) for p in pts} == {
        (d, a, b) for d in ("HD", "HS") for a, b in v.POINTS}
    drop = ("seed", "workers", "checkpoint_every", "source")
    for p in pts:
        sc = parse_scene(p.scene)
        want = v.scene_for(sc.dims, sc.alpha, sc.beta, v.run_for(sc.beta, v.FULL)).to_dict()
        got = sc.to_dict()
        assert {k: x for k, x in got.items() if k not in drop} == \
            {k: x for k, x in want.items() if k not in drop}, p.label
    for p in pts[1:3] + pts[12:13]:   # (HD 0.9, 0), (HD 0.9, 0.5), (HS 0.7, -0.5)
        sc = parse_scene(p.scene)
        cols, _ = theory_columns(sweep.theory, scene_params(sc))
        th = v.theory(sc.dims, sc.alpha, sc.beta)
        assert cols["theta_ma"] == th["theta_ma"]
        assert cols["gamma_w_gain"] == th["gamma_w_gain_ma"]
        for c in ("theta", "a20", "a02", "a11", "a00_1"):
            if sc.dims == "HS" or c != "a00_1":
                ref = th["theta_sonine" if c == "theta" else f"{c}_sonine"]
                assert cols[f"{c}_sonine"] == pytest.approx(ref, rel=1e-9, abs=1e-12), c


def test_changed_theory_recomputes_columns_without_rerunning_points(quick_run, tmp_path):
    import shutil

    sweep, out, first = quick_run
    shutil.copytree(out, tmp_path / "c")
    raw = quick_raw()
    raw["theory"] = [{"quantity": "gamma_w", "approx": "ma"},
                     {"quantity": "theta_hcs", "approx": "sonine", "column": "theta_sonine",
                      "params": {"variant": "linear"}}]
    res = run_sweep(parse_sweep(raw), tmp_path / "c", serial=True, quiet=True, figures=False)
    assert res["ran"] == 0 and res["skipped"] == 4
    t = res["table"]
    assert "theta_ma" not in t and list(t["theta_dsmc"]) == list(first["table"]["theta_dsmc"])
    for _, row in t.iterrows():
        p = dict(alpha=row["alpha"], beta=row["beta"], kappa=0.5)
        assert row["gamma_w_ma"] == evaluate("gamma_w", "HD", **p)
        assert row["theta_sonine"] == evaluate("theta_hcs", "HD", approx="sonine",
                                               variant="linear", **p)

"""Cheap HCS DSMC runs shared by the DSMC-against-theory tests (one run per point and session).

Each point is run once per test session (``functools.lru_cache``) with >= 4 replicas, so its
error bars are replica SEMs over the detected steady window (``kinetics_sym.dsmc.steady``).
The runs start from the Maxwellian-approximation theta_HCS: the transient then biases theta
towards the MA value, i.e. against the Sonine theory the tests expect DSMC to confirm.
"""
import functools
import tempfile
from pathlib import Path

from kinetics_sym.dsmc import parse_scene, run_scene
from kinetics_sym.numeric import evaluate

_TMP = Path(tempfile.mkdtemp(prefix="kinetics_sym_hcs_runs_"))


def within(stat: dict, expect: float, allowance: float, k: float = 3.0) -> bool:
    """The window check of a DSMC mean: |mean - expect| <= k SEM + allowance.

    ``allowance`` is the known systematic error of the theory being checked (its truncation
    error at this point, from the long runs of tables/hcs_dsmc_validation.csv).
    """
    return abs(stat["mean"] - expect) <= k * stat["sem"] + allowance


@functools.lru_cache(maxsize=None)
def hcs_summary(dims: str, alpha: float, beta: float, kappa: float, N: int = 10000,
                replicas: int = 4, s_max: float = 20.0, seed: int = 5,
                batch_prob: float = 0.05) -> dict:
    """summary.json of a free-cooling run to the HCS, started at theta = theta_MA."""
    record = ["theta", "a20", "a02", "a11"] + (["a00_1"] if dims == "HS" else [])
    theta0 = float(evaluate("theta_hcs", dims, alpha=alpha, beta=beta, kappa=kappa))
    scene = parse_scene({
        "particles": {"dims": dims, "kappa": kappa},
        "collisions": {"alpha": alpha, "beta": beta},
        "initial": {"type": "maxwellian", "T": 1.0, "theta": theta0},
        "run": {"N": N, "collisions_per_particle": s_max, "seed": seed, "replicas": replicas,
                "batch_prob": batch_prob},
        "observables": {"record": record, "every": 0.25, "steady_from": 2.0}})
    out = _TMP / f"{dims}_{alpha}_{beta}_{kappa}_{N}_{replicas}_{s_max}_{seed}_{batch_prob}"
    return run_scene(scene, out, progress=False)

"""The fixed points of the accuracy/cost study and the DSMC runs of each route.

Uniform particles throughout (kappa = 1/2 for disks, 2/5 for spheres, as in the HCS validation
table ``tables/hcs_dsmc_validation.csv``).

* **HCS** (free cooling; theta, a20, a02, a11, a00_1 for spheres, and the tail exponents
  gamma_w, gamma_cw): (alpha, beta) = (0.9, 0) moderate, (0.7, 0.5), (0.5, 0) strongly
  inelastic, (0.9, -0.9) near beta = -1; reference: the validation table.
* **splitting thermostat** (T_st, theta_st and the steady cumulants a20_st, a02_st, a11_st,
  a00_1_st for spheres; docs/driven.md): alpha = 0.8, beta = 0, eps = 0.5 (the example scene
  ``docs/scenes/splitting.toml``; disks and spheres) and, for disks, the strongly inelastic
  alpha = 0.5, beta = -0.5, eps = 0.5; reference: DSMC N = 5e4 x 4 replicas of this study for
  T_st and theta_st, ``tables/splitting_validation.csv`` for the cumulants (where it has the
  point).
* **Langevin drag** on smooth particles (T_st, a2_st): linear drag alpha = 0.6, xi0 = 0.445
  (``docs/scenes/langevin_linear.toml``) and quadratic drag alpha = 0.8, xi0 = 1, gamma = 0.1
  (``docs/scenes/langevin_quadratic.toml``); reference as for splitting.
* **flux relaxation rates** (nu_eta, nu_tt, nu_tr, nu_rt, nu_rr): the points of the DSMC table
  ``tables/flux_rates_dsmc.csv`` (:func:`kinetics_sym.accuracy.reference.flux_reference`; the
  cases are built by :func:`kinetics_sym.accuracy.study.flux_cases`); its DSMC route runs are
  :data:`FLUX_DSMC` (:mod:`.flux_routes`).

DSMC route runs (:func:`dsmc_plan`): N = 1e3 and 1e4 with 4 replicas and N = 1e5 with 1, over
the reference's window; N = 1e6 with 1 replica and a short run (s = 8..12) at the HD (0.9, 0)
HCS point only (the machine is shared: see docs/accuracy.md). Near beta = -1 theta relaxes over
s ~ 15/(1 + beta) collisions per particle (a window of s = 150..210), so that point has N = 1e3
x 4 and N = 1e4 x 1 only.
"""
from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Case", "DsmcRun", "KAPPA", "HCS_QUANTITIES", "SPLITTING_QUANTITIES", "cases",
           "dsmc_plan", "FAMILIES", "check_families", "FLUX_DSMC"]

KAPPA = {"HD": 0.5, "HS": 0.4}
FAMILIES = ("hcs", "splitting", "drag", "flux")
HCS_QUANTITIES = {"HD": ("theta", "a20", "a02", "a11"),
                  "HS": ("theta", "a20", "a02", "a11", "a00_1")}
TAIL_QUANTITIES = ("gamma_w", "gamma_cw")
SPLITTING_QUANTITIES = {"HD": ("T_st", "theta_st", "a20_st", "a02_st", "a11_st"),
                        "HS": ("T_st", "theta_st", "a20_st", "a02_st", "a11_st", "a00_1_st")}

HCS_POINTS = ((0.9, 0.0), (0.7, 0.5), (0.5, 0.0), (0.9, -0.9))
SPLITTING_POINTS = ((0.8, 0.0, 0.5), (0.5, -0.5, 0.5))          # alpha, beta, eps
DRAG_POINTS = ((0.6, 0.445, 0.0), (0.8, 1.0, 0.1))              # alpha, xi0, gamma
QUICK_HCS, QUICK_SPLITTING, QUICK_DRAG = ((0.9, 0.0),), ((0.8, 0.0, 0.5),), ((0.6, 0.445, 0.0),)
#: the flux point of the quick study (dims, alpha, beta)
QUICK_FLUX = ("HD", 0.9, 0.0)
#: DSMC route runs of the flux relaxation rates: {case key: [(N, replicas), ...]} (the
#: measurement of kinetics_sym.studies.flux_rates with one repeat; the reference has N = 5e4 x 8
#: replicas x 2 repeats, so N = 1e5 x 4 costs about half of it); quick: N = 1e3 x 4
FLUX_DSMC = {"flux_HD_a0.9_b0": [(1000, 4), (10000, 4), (100000, 4)]}
QUICK_FLUX_DSMC = {"flux_HD_a0.9_b0": [(1000, 4)]}


@dataclass(frozen=True)
class Case:
    """One point of the study: a family, its parameters and the quantities measured there."""

    family: str
    dims: str
    params: dict = field(hash=False)
    quantities: tuple

    @property
    def key(self) -> str:
        """Stable label, e.g. ``hcs_HD_a0.9_b0`` (also the DSMC sweep point label)."""
        short = {"alpha": "a", "beta": "b", "eps": "e", "xi0": "x", "gamma": "g"}
        parts = [f"{short[k]}{v:g}" for k, v in self.params.items() if k in short]
        return "_".join([self.family, self.dims, *parts])

    def evaluator_params(self) -> dict:
        """Keyword parameters of ``evaluate`` (dims aside) at this point."""
        p = dict(self.params)
        if self.family in ("splitting", "drag"):
            p["driving"] = self.family
        return p


def check_families(families) -> tuple:
    """The families to run (default: all of :data:`FAMILIES`); ValueError for unknown names."""
    fams = tuple(FAMILIES if families is None else families)
    bad = [f for f in fams if f not in FAMILIES]
    if bad or not fams:
        raise ValueError(f"families={list(fams)!r} is not allowed; allowed values: "
                         f"{', '.join(FAMILIES)} (one or more)")
    return tuple(f for f in FAMILIES if f in fams)


def cases(quick: bool = False, families=None) -> list[Case]:
    """The fixed points of the HCS, splitting and drag families (``quick``: one point a
    family, disks only); ``families`` selects some of them (the flux cases come from the DSMC
    table: :func:`kinetics_sym.accuracy.study.flux_cases`)."""
    fams = check_families(families)
    out = []
    for dims in (("HD",) if quick else ("HD", "HS")):
        k = KAPPA[dims]
        for a, b in (QUICK_HCS if quick else HCS_POINTS):
            out.append(Case("hcs", dims, {"alpha": a, "beta": b, "kappa": k},
                            HCS_QUANTITIES[dims] + TAIL_QUANTITIES))
        for a, b, e in (QUICK_SPLITTING if quick else SPLITTING_POINTS[:1 if dims == "HS" else None]):
            out.append(Case("splitting", dims, {"alpha": a, "beta": b, "kappa": k, "eps": e},
                            SPLITTING_QUANTITIES[dims]))
    for dims, (a, x0, g) in ([("HD", p) for p in QUICK_DRAG] if quick
                             else [("HD", DRAG_POINTS[0]), ("HS", DRAG_POINTS[1])]):
        out.append(Case("drag", dims, {"alpha": a, "xi0": x0, "gamma": g}, ("T_st", "a2_st")))
    return [c for c in out if c.family in fams]


@dataclass(frozen=True)
class DsmcRun:
    """One DSMC route (or reference) run at a case: N x replicas over a window."""

    route: str            # "DSMC N=1e4 x4" or "reference"
    N: int
    replicas: int
    length: float         # collisions per particle (HCS) or reduced time t (driven)
    steady_from: float    # earliest start of the steady window, same unit


def _name(n: int, r: int) -> str:
    return f"DSMC N=1e{len(str(n)) - 1} x{r}"


#: shorter windows of the quick study (its DSMC rows then carry some of the transient)
QUICK_WINDOW = {"hcs": (14.0, 8.0), "splitting": (20.0, 8.0), "drag": (15.0, 6.0)}


def run_window(case: Case, quick: bool = False) -> tuple[float, float]:
    """(length, steady_from) of the runs at a case: s for the HCS, t for driven states.

    HCS: s = 20 from s = 8 (the validation table's window) for beta >= 0; for beta < 0 the
    rotational relaxation takes s ~ 1/(1 + beta), and the window is that of
    ``derivations/validate_hcs.py`` (s_from = 15/(1 + beta), length max(12, 6/(1 + beta))).
    Splitting: t = 30 from t = 10 (relaxation in t ~ a few); drag: t = 20 from t = 8.
    Quick: :data:`QUICK_WINDOW`.
    """
    if quick:
        return QUICK_WINDOW[case.family]
    if case.family == "hcs":
        b = case.params["beta"]
        if b >= 0:
            return 20.0, 8.0
        s_from = round(max(8.0, 15.0 / (1.0 + b)), 1)
        return round(s_from + max(12.0, 6.0 / (1.0 + b)), 1), s_from
    return (30.0, 10.0) if case.family == "splitting" else (20.0, 8.0)


def dsmc_plan(case: Case, quick: bool = False) -> list[DsmcRun]:
    """The DSMC runs at ``case``: the routes (and, for driven states, the reference run)."""
    length, start = run_window(case, quick)
    if quick:   # the CI check: seconds, not minutes
        runs = [DsmcRun(_name(1000, 2), 1000, 2, length, start)]
        if case.family == "hcs":
            runs.append(DsmcRun(_name(10000, 1), 10000, 1, length, start))
        return runs
    near_smooth = case.family == "hcs" and case.params["beta"] < 0
    if near_smooth:   # s = 210 a run: N = 1e4 x 4 alone would cost 8e6 collisions
        return [DsmcRun(_name(1000, 4), 1000, 4, length, start),
                DsmcRun(_name(10000, 1), 10000, 1, length, start)]
    runs = [DsmcRun(_name(1000, 4), 1000, 4, length, start),
            DsmcRun(_name(10000, 4), 10000, 4, length, start),
            DsmcRun(_name(100000, 1), 100000, 1, length, start)]
    if case.family == "hcs" and case.dims == "HD" and \
            (case.params["alpha"], case.params["beta"]) == (0.9, 0.0):
        runs.append(DsmcRun(_name(1000000, 1), 1000000, 1, 12.0, start))   # short: s = 8..12
    if case.family in ("splitting", "drag"):
        runs.append(DsmcRun("reference", 50000, 4, length, start))
    return runs

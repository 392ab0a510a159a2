"""Steady windows of DSMC time series: end of the transient (MSER-5) and errors with tau_int.

A steady mean is only as good as its window. Averaging from a fixed s hides a slow transient
(at HD (0.9, 0) theta averages 0.4478 over s in [8, 12) but 0.4422-0.4428 over [12, 40)), so
the start of the window is *detected*:

* **Truncation point: MSER-5** (marginal standard error rule; White, Simulation 69, 323 (1997);
  White, Cobb & Spratt, WSC 2000). The series is cut into batch means Z_1..Z_k of 5 records,
  and the truncation d* minimises MSER(d) = sum_{i>d} (Z_i - Zbar_d)^2 / (k - d)^2 over
  d <= k/2 (a minimum in the second half means the series is not long enough to call steady;
  the search is restricted to the first half, as is usual). MSER is applied to the replica-mean
  series of each observable, and the window starts at the latest of these points (one window
  for all observables of a run).
* **Errors.** The integrated autocorrelation time tau_int (in records) is estimated with
  Sokal's automatic window (smallest M with M >= 5 tau(M), tau(M) = 1 + 2 sum_{t<=M} rho(t),
  rho averaged over replicas). With R >= 4 replicas the SEM is the replica SEM of the window
  means (the time correlation is then inside it). With fewer, tau_int from a short window is
  itself poorly determined, so the SEM is the largest of sqrt(var tau_int/(R n)) (pooled
  within-replica variance), the replica SEM (R = 2, 3) and the batch-means SEM (R = 1, up to
  10 batches). All are reported.

Maintained libraries (pymbar's ``detect_equilibration``) are not dependencies of the package;
MSER-5 is the standard method of the simulation-output literature and fits in a few lines.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["COOLING_SCALES", "MIN_REPLICAS_FOR_REPLICA_SEM", "integrated_autocorrelation_time",
           "mser_truncation", "steady_statistics", "steady_window"]

#: below this many replicas the SEM uses tau_int instead of the replica scatter
MIN_REPLICAS_FOR_REPLICA_SEM = 4
BATCH = 5


def mser_truncation(y, batch: int = BATCH) -> int:
    """Number of leading records to discard (MSER with batch means of ``batch`` records).

    Parameters
    ----------
    y : array_like, shape (n,)
        One time series (e.g. the replica mean of an observable at successive records).
    batch : int
        Records per batch mean (5: MSER-5). Series shorter than 4 batches use single records.

    Returns
    -------
    int
        The truncation point in records, a multiple of ``batch`` (0 for a short or constant
        series), at most half the series.

    Examples
    --------
    >>> import numpy as np
    >>> y = np.r_[np.linspace(1.0, 0.0, 20), np.zeros(80)] + 0.01 * np.cos(np.arange(100))
    >>> 15 <= mser_truncation(y) <= 25
    True
    """
    y = np.asarray(y, dtype=float)
    if y.size < 2 or not np.all(np.isfinite(y)):
        return 0
    if y.size < 4 * batch:
        batch = 1
    k = y.size // batch
    z = y[y.size - k * batch:].reshape(k, batch).mean(axis=1)  # drop the oldest remainder
    off = y.size - k * batch
    # suffix sums give MSER(d) for all d at once
    s1 = np.cumsum(z[::-1])[::-1]
    s2 = np.cumsum((z * z)[::-1])[::-1]
    m = np.arange(k, 0, -1, dtype=float)  # k - d
    sse = np.maximum(s2 - s1 * s1 / m, 0.0)
    stat = sse / (m * m)
    d_max = max(0, k // 2)
    d = int(np.argmin(stat[:d_max + 1]))
    return off + d * batch if d else 0


def _mser_limit(n: int, batch: int = BATCH) -> int:
    """Largest truncation :func:`mser_truncation` can return for a series of n records."""
    if n < 4 * batch:
        batch = 1
    k = n // batch
    return n - k * batch + (k // 2) * batch


def integrated_autocorrelation_time(series, c: float = 5.0) -> float:
    """tau_int = 1 + 2 sum rho(t) in records, with Sokal's window (rho averaged over series).

    Parameters
    ----------
    series : sequence of array_like
        One or more series of equal length (replicas).
    c : float
        Window constant: the sum runs to the smallest M with M >= c tau(M).

    Returns
    -------
    float
        Clipped below at 1 (the SEM is never below the one of uncorrelated records); 1.0 for
        series that are too short (< 4) or constant.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> x = np.zeros(20000)
    >>> e = rng.standard_normal(20000)
    >>> for t in range(1, x.size):
    ...     x[t] = 0.8 * x[t - 1] + e[t]
    >>> abs(integrated_autocorrelation_time([x]) - 9.0) < 1.5   # (1 + 0.8)/(1 - 0.8)
    True
    """
    arrs = [np.asarray(s, dtype=float) for s in series]
    n = min((a.size for a in arrs), default=0)
    if n < 4:
        return 1.0
    acf = np.zeros(n)
    used = 0
    nfft = 1 << int(math.ceil(math.log2(2 * n)))
    for a in arrs:
        x = a[:n] - a[:n].mean()
        v = float(x @ x)
        if v <= 0.0:
            continue
        f = np.fft.rfft(x, nfft)
        acf += np.fft.irfft(f * np.conj(f), nfft)[:n] / v
        used += 1
    if used == 0:
        return 1.0
    rho = acf / used
    taus = 2.0 * np.cumsum(rho) - 1.0  # tau(M) = 1 + 2 sum_{t=1..M} rho(t)
    ok = np.flatnonzero(np.arange(n) >= c * taus)
    tau = taus[ok[0]] if ok.size else taus[-1]
    return float(max(tau, 1.0))


def _batch_means_sem(v: np.ndarray) -> float:
    """SEM from up to 10 contiguous batch means of one series (NaN below 4 records)."""
    nb = min(10, v.size // 2)
    if nb < 2:
        return float("nan")
    b = np.array([x.mean() for x in np.array_split(v, nb)])
    return float(b.std(ddof=1) / math.sqrt(nb))


def steady_statistics(values_per_replica) -> dict:
    """Mean, SEM, tau_int and effective sample size of one observable over its window.

    Parameters
    ----------
    values_per_replica : sequence of array_like
        The window's records of each replica.

    Returns
    -------
    dict
        ``mean``; ``sem`` (replica SEM with >= 4 replicas, else the most conservative of the
        estimates, module docstring);
        ``sem_replicas`` (NaN with one replica); ``sem_tau``; ``tau_int`` (records);
        ``n_records`` (all replicas); ``n_eff`` = n_records/tau_int.
    """
    arrs = [np.asarray(v, dtype=float) for v in values_per_replica if len(v)]
    nan = float("nan")
    if not arrs:
        return {"mean": nan, "sem": nan, "sem_replicas": nan, "sem_tau": nan, "tau_int": nan,
                "n_records": 0, "n_eff": 0.0}
    means = np.array([a.mean() for a in arrs])
    n = int(sum(a.size for a in arrs))
    mean = float(means.mean())
    sem_rep = float(means.std(ddof=1) / math.sqrt(means.size)) if means.size > 1 else nan
    tau = integrated_autocorrelation_time(arrs)
    dev = np.concatenate([a - a.mean() for a in arrs])
    dof = n - len(arrs)
    var = float(dev @ dev) / dof if dof > 0 else nan
    sem_tau = math.sqrt(var * tau / n) if dof > 0 else nan
    if means.size >= MIN_REPLICAS_FOR_REPLICA_SEM:
        sem = sem_rep
    else:  # few replicas: tau_int from a short window is itself uncertain; take the largest
        cands = [sem_tau, sem_rep] + ([_batch_means_sem(arrs[0])] if means.size == 1 else [])
        finite = [x for x in cands if math.isfinite(x)]
        sem = max(finite) if finite else nan
    return {"mean": mean, "sem": float(sem), "sem_replicas": sem_rep, "sem_tau": float(sem_tau),
            "tau_int": tau, "n_records": n, "n_eff": n / tau}


#: observables that are not stationary in free cooling (they follow Haff's law)
COOLING_SCALES = ("T", "T_t", "T_r")


def steady_window(records_per_replica, names, key: str = "s", lower: float = 0.0,
                  cooling: bool = False) -> dict:
    """Detect one steady window for a run and average every observable over it.

    Parameters
    ----------
    records_per_replica : sequence of sequence of dict
        Each replica's records (dicts with ``key`` and the observable names).
    names : sequence of str
        Observables to average.
    key : str
        ``"s"`` or ``"t"``: the variable of ``lower``.
    lower : float
        Earliest allowed start (the scene's ``steady_from``/``steady_from_t``).
    cooling : bool
        Free cooling: the temperatures (:data:`COOLING_SCALES`) are not stationary and take no
        part in the detection (their "steady" means are window averages only).

    Returns
    -------
    dict
        ``window``: {``<key>_from`` (detected start, the ``key`` value of the first record of
        the window in replica 0), ``requested_from``, ``method``, ``discarded_records``
        (per replica, after ``lower``), ``per_observable`` (MSER start of each observable used
        for the detection), ``at_limit`` (True when the start is the largest MSER allows, half
        the series: the run is too short to be sure the transient is over)};
        ``steady``: {name: :func:`steady_statistics`}.
    """
    region = [[r for r in recs if r[key] >= lower - 1e-12] for recs in records_per_replica]
    n = min((len(r) for r in region), default=0)
    used = [c for c in names if not (cooling and c in COOLING_SCALES)]
    per_obs, d_star = {}, 0
    for c in used:
        y = np.array([[r[c] for r in reg[:n]] for reg in region], dtype=float).mean(axis=0)
        if n and np.all(np.isfinite(y)):
            d = mser_truncation(y)
            per_obs[c] = float(region[0][d][key])
            d_star = max(d_star, d)
    start = float(region[0][d_star][key]) if n else float("nan")
    steady = {c: steady_statistics([[r[c] for r in reg[d_star:]] for reg in region])
              for c in names}
    window = {f"{key}_from": start, "requested_from": float(lower), "method": "MSER-5",
              "discarded_records": int(d_star), "per_observable": per_obs,
              "at_limit": bool(n and used and d_star >= _mser_limit(n))}
    return {"window": window, "steady": steady}

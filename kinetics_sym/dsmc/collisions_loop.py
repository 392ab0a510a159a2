"""Reference per-pair Python loop of the DSMC step (tests and the speed-up benchmark).

The same algorithm as :func:`kinetics_sym.dsmc.collisions.collide_step`, event by event: lead
trials, pair test u2 (|v_i| + |v_j|) < |g| and sigma sampled from (g.sigma)/(beta_1 |g|). It
consumes the random numbers of a step exactly like the vectorised step, so both give the same
state up to round-off whenever no lead exceeds its event's speed scale (extra trials draw fresh
numbers where they are created, which differs between the two).
"""
from __future__ import annotations

import math

import numpy as np

from kinetics_sym.dsmc.collisions import ParticleState, split_events
from kinetics_sym.dsmc.pair_update import _Z_LEVELS, CollisionModel

__all__ = ["collide_pairs_loop", "draw_candidates"]


def draw_candidates(rng: np.random.Generator, n: int, m: int, v_m: float):
    """Draw m events: lead i, partner j != i, t1 = u1 v_m, u2 and the sigma uniform.

    One ``rng.random((3, m))`` block, split by :func:`~kinetics_sym.dsmc.collisions.split_events`
    like the vectorised step. Returns ``(i, j, t1, u2, a)``.
    """
    r = rng.random((3, m))
    i, j = np.empty(m, dtype=np.intp), np.empty(m, dtype=np.intp)
    split_events(r[0], r[1], i, j, n, v_m)
    return i, j, r[0], r[1], r[2]


def _sigma(g: list, gn: float, a: float, d_t: int):
    gh = [x / gn for x in g]
    if d_t == 2:
        s = 2.0 * a - 1.0
        c = math.sqrt(1.0 - s * s)
        return [c * gh[0] - s * gh[1], c * gh[1] + s * gh[0]], gn * c
    t = a * _Z_LEVELS
    k = math.floor(t)
    f = t - k
    z = k * (2.0 / _Z_LEVELS) + (1.0 / _Z_LEVELS - 1.0)
    rho = math.sqrt(1.0 - z * z)
    cp = math.cos(f * (2.0 * math.pi))
    sp = math.sqrt(1.0 - cp * cp)
    if f > 0.5:
        sp = -sp
    h = [gh[0] + rho * cp, gh[1] + rho * sp, gh[2] + z]
    hn = math.sqrt(h[0] ** 2 + h[1] ** 2 + h[2] ** 2)
    if hn < 1e-8:
        h, hn = [2.0 * x for x in gh], 2.0
    return [x / hn for x in h], gn * hn * 0.5


def _collide_pair(model: CollisionModel, X, p: int, q_: int, sg: list, vn: float) -> None:
    d_t = model.d_t
    a, b, k = model.abar, model.bbar, model.spin_factor
    xp, xq = X[:, p], X[:, q_]
    v12 = [xp[x] - xq[x] for x in range(d_t)]
    if model.smooth:
        qv = [a * vn * sg[x] for x in range(d_t)]
    else:
        nr = X.shape[0] - d_t
        s12 = [0.5 * (xp[d_t + x] + xq[d_t + x]) for x in range(nr)]
        if d_t == 2:
            sxs = [sg[1] * s12[0], -sg[0] * s12[0]]
        else:
            sxs = [sg[1] * s12[2] - sg[2] * s12[1], sg[2] * s12[0] - sg[0] * s12[2],
                   sg[0] * s12[1] - sg[1] * s12[0]]
        qv = [a * vn * sg[x] + b * (v12[x] - vn * sg[x] - sxs[x]) for x in range(d_t)]
        if d_t == 2:
            sxq = [sg[0] * qv[1] - sg[1] * qv[0]]
        else:
            sxq = [sg[1] * qv[2] - sg[2] * qv[1], sg[2] * qv[0] - sg[0] * qv[2],
                   sg[0] * qv[1] - sg[1] * qv[0]]
        for x in range(nr):
            xp[d_t + x] -= k * sxq[x]
            xq[d_t + x] -= k * sxq[x]
    for x in range(d_t):
        xp[x] -= qv[x]
        xq[x] += qv[x]


def collide_pairs_loop(model: CollisionModel, state: ParticleState, rng: np.random.Generator,
                       m: int) -> tuple[int, int]:
    """One step of m events as a plain per-pair loop; returns (accepted, violations)."""
    d_t, n_p = model.d_t, state.N
    vm = state.v_max
    i, j, t1, u2, ang = draw_candidates(rng, n_p, m, vm)
    X, speed = state.X, state.speed
    accepted = violations = 0
    vmax = state.v_max
    for c in range(m):
        p = int(i[c])
        sp = speed[p]
        if not t1[c] < sp:
            continue
        trials = [(int(j[c]), u2[c], ang[c])]
        n_extra = math.ceil((sp - t1[c]) / vm) - 1
        if n_extra > 0:
            state.extra_trials += n_extra
            r = rng.random((3, n_extra))
            for e in range(n_extra):
                q_ = min(int(r[0, e] * (n_p - 1)), n_p - 2)
                trials.append((q_ + (q_ >= p), r[1, e], r[2, e]))
        for q_, uu, aa in trials:
            xp, xq = X[:, p], X[:, q_]
            g = [xp[x] - xq[x] for x in range(d_t)]
            gn = math.sqrt(sum(x * x for x in g))
            bnd = speed[p] + speed[q_]
            if gn > bnd * (1.0 + 1e-12):
                violations += 1
            if not uu * bnd < gn:
                continue
            sg, vn = _sigma(g, gn, aa, d_t)
            _collide_pair(model, X, p, q_, sg, vn)
            speed[p] = math.sqrt(sum(xp[x] ** 2 for x in range(d_t)))
            speed[q_] = math.sqrt(sum(xq[x] ** 2 for x in range(d_t)))
            vmax = max(vmax, speed[p], speed[q_])
            accepted += 1
    state.v_max = vmax
    return accepted, violations

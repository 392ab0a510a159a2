"""Batched, vectorised Bird acceptance-rejection for inelastic rough hard disks and spheres.

Collision rule (thesis Sec. IRHS, Eqs. ``coll_rules_IRHS`` and ``red_coef_rest``), in units
m = sigma = 1 so that I = kappa/4::

    Q/m   = abar (sigma.v12) sigma + bbar [v12 - (sigma.v12) sigma - sigma x S12]
    v1,2' = v1,2 -/+ Q/m,     w1,2' = w1,2 - (2/kappa) sigma x Q
    abar  = (1+alpha)/2,      bbar = kappa/(1+kappa) (1+beta)/2,  S12 = (w1+w2)/2

Algorithm (thesis Sec. DSMC, Alg. ``DSMC_main``): per step, M candidate pairs (i, j != i) are drawn
uniformly together with one uniform u and the angles of a random unit vector sigma. A candidate is
accepted with probability |v12.sigma|/B, where B = 2 v_max >= |v1| + |v2| >= |v12.sigma| is a
true upper bound. The test is done in two stages with the *same* u: a cheap pre-filter
``u B < |v1| + |v2|`` using the stored speeds, then the exact test ``u B < |v12.sigma|`` only for
survivors, so sigma and the velocity gathers are computed for about a quarter of the candidates.

Batching without bias: candidates are split into *waves*; wave 1 holds every candidate whose two
particles do not appear in an earlier candidate of the step, the rest is deferred (not dropped) to
the next wave, and so on. No particle collides twice in one wave (one vectorised batch), and
candidates that share a particle are processed in their original order, so a step gives exactly
the result of the sequential per-pair loop :func:`collide_pairs_loop` fed with the same random
numbers. The per-step collision probability therefore does not bias the collisional dynamics; it
only sets the splitting step with a thermostat and the bound refresh interval.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["CollisionModel", "ParticleState", "collide_step", "collide_pairs_loop",
           "draw_candidates", "refresh_bound"]


class CollisionModel:
    """Constants of the IRHS collision rule for one (dims, alpha, beta, kappa).

    Parameters
    ----------
    d_t, d_r : int
        Translational and rotational degrees of freedom (2, 1) or (3, 3).
    alpha, beta, kappa : float
        Coefficients of normal and tangential restitution and reduced moment of inertia.
        ``beta = -1`` is the smooth model: no rotational arrays are carried.
    """

    def __init__(self, d_t: int, d_r: int, alpha: float, beta: float, kappa: float):
        self.d_t, self.d_r = int(d_t), int(d_r)
        self.alpha, self.beta, self.kappa = float(alpha), float(beta), float(kappa)
        self.smooth = self.beta == -1.0
        self.abar = 0.5 * (1.0 + self.alpha)
        self.bbar = self.kappa / (1.0 + self.kappa) * 0.5 * (1.0 + self.beta)
        self.inertia = 0.25 * self.kappa
        self.spin_factor = 2.0 / self.kappa  # sigma/(2I) with sigma = 1


class ParticleState:
    """Velocities and bookkeeping arrays of one replica (structure of arrays).

    Attributes
    ----------
    v : ndarray, shape (d_t, N)
        Translational velocities (simulation units, scaled by the factor ``scale``).
    w : ndarray, shape (d_r, N) or None
        Angular velocities; ``None`` for smooth particles.
    speed : ndarray, shape (N,)
        |v_i|, maintained for colliders only.
    stamp : ndarray, shape (N,), int32
        Scratch for the first-occurrence test of the wave decomposition (never reset).
    v_max : float
        Upper bound of max_i |v_i|, raised after every wave, recomputed exactly on rescaling.
    """

    def __init__(self, v: np.ndarray, w: np.ndarray | None):
        self.v = np.ascontiguousarray(v, dtype=float)
        self.w = None if w is None else np.ascontiguousarray(w, dtype=float)
        self.N = self.v.shape[1]
        self.speed = np.sqrt(np.einsum("ij,ij->j", self.v, self.v))
        self.stamp = np.zeros(self.N, dtype=np.int32)
        self.v_max = float(self.speed.max())
        self.pending = None  # candidates carried over to the next step (see collide_step)

    @property
    def bound(self) -> float:
        """Rate bound B = 2 v_max of |v12.sigma| (simulation units)."""
        return 2.0 * self.v_max


def refresh_bound(state: ParticleState) -> None:
    """Recompute speeds and the exact v_max (O(N); after driving or rescaling)."""
    np.sqrt(np.einsum("ij,ij->j", state.v, state.v), out=state.speed)
    state.v_max = float(state.speed.max())


def draw_candidates(rng: np.random.Generator, n: int, m: int, d_t: int):
    """Draw m candidate pairs (i, j != i), uniforms u and sigma angles (thesis Alg. DSMC_main)."""
    i = rng.integers(0, n, m)
    j = i + rng.integers(1, n, m)
    j[j >= n] -= n
    u = rng.random(m)
    ang = rng.random((d_t - 1, m))
    return i, j, u, ang


def _sigma(ang: np.ndarray, d_t: int) -> np.ndarray:
    """Unit vectors uniform on the circle (HD) or sphere (HS) from uniforms."""
    if d_t == 2:
        phi = (2.0 * math.pi) * ang[0]
        return np.stack((np.cos(phi), np.sin(phi)))
    z = 2.0 * ang[0] - 1.0
    phi = (2.0 * math.pi) * ang[1]
    r = np.sqrt(1.0 - z * z)
    return np.stack((r * np.cos(phi), r * np.sin(phi), z))


def _sqnorm(a: np.ndarray) -> np.ndarray:
    out = a[0] * a[0]
    for x in range(1, a.shape[0]):
        out += a[x] * a[x]
    return out


def _collide(model: CollisionModel, state: ParticleState, ii, jj, sig, vn, v1, v2):
    """Apply the IRHS rule to accepted pairs (disjoint particles); returns new speeds."""
    a, b = model.abar, model.bbar
    neg = vn < 0.0
    sig[:, neg] *= -1.0
    vn = np.abs(vn)
    v12 = v1 - v2
    if model.smooth:
        q = (a * vn) * sig
    else:
        w = state.w
        w1, w2 = np.take(w, ii, axis=1), np.take(w, jj, axis=1)
        s12 = 0.5 * (w1 + w2)
        if model.d_t == 2:
            sxs = np.stack((sig[1] * s12[0], -sig[0] * s12[0]))
        else:
            sxs = np.stack((sig[1] * s12[2] - sig[2] * s12[1],
                            sig[2] * s12[0] - sig[0] * s12[2],
                            sig[0] * s12[1] - sig[1] * s12[0]))
        q = (a * vn) * sig + b * (v12 - vn * sig - sxs)
        k = model.spin_factor
        if model.d_t == 2:
            sxq = (sig[0] * q[1] - sig[1] * q[0])[None, :]
        else:
            sxq = np.stack((sig[1] * q[2] - sig[2] * q[1],
                            sig[2] * q[0] - sig[0] * q[2],
                            sig[0] * q[1] - sig[1] * q[0]))
        w1 -= k * sxq
        w2 -= k * sxq
        for x in range(w.shape[0]):
            w[x][ii] = w1[x]
            w[x][jj] = w2[x]
    v1 -= q
    v2 += q
    v = state.v
    for x in range(model.d_t):
        v[x][ii] = v1[x]
        v[x][jj] = v2[x]
    s1 = np.sqrt(_sqnorm(v1))
    s2 = np.sqrt(_sqnorm(v2))
    state.speed[ii] = s1
    state.speed[jj] = s2
    return s1, s2


def collide_step(model: CollisionModel, state: ParticleState, rng: np.random.Generator,
                 m: int, flush: bool = True) -> tuple[int, int]:
    """Run one step of m new candidate pairs; returns (accepted collisions, bound violations).

    The bound B = 2 v_max is fixed for the candidates drawn in this step (the step then lasts
    M/(N Omega B/4) in time); a candidate with |v1| + |v2| > B counts as a violation (its
    acceptance probability would exceed one). v_max is raised after each wave with the new
    speeds of the colliders.

    Candidates that conflict with an earlier candidate are deferred to the next wave. With
    ``flush=False`` only one wave is run and the deferred candidates are carried over to the
    front of the next call (they keep their own ``u B``), which preserves the sequential order and
    saves the fixed cost of the small trailing waves; call with ``flush=True`` before the
    velocities are touched by anything else (driving, rescaling, observables).
    """
    d_t = model.d_t
    i, j, u, ang = draw_candidates(rng, state.N, m, d_t)
    bnd = np.full(m, state.bound)
    ub = u * bnd
    if state.pending is not None:
        pi, pj, pub, pbnd, pang = state.pending
        i, j = np.concatenate((pi, i)), np.concatenate((pj, j))
        ub, bnd = np.concatenate((pub, ub)), np.concatenate((pbnd, bnd))
        ang = np.concatenate((pang, ang), axis=1)
        state.pending = None
    accepted = violations = 0
    stamp, speed = state.stamp, state.speed
    while i.size:
        n = i.size
        # first-occurrence test: candidate k is free if neither particle appears earlier
        flat = np.empty(2 * n, dtype=np.intp)
        flat[0::2] = i
        flat[1::2] = j
        pos = np.arange(2 * n - 1, -1, -1, dtype=np.int32)
        stamp[flat[::-1]] = pos  # the last write (smallest position) wins
        k2 = pos[-1::-2]
        free = (stamp[i] == k2) & (stamp[j] == k2 + 1)
        if free.all():
            ii, jj, ubw, bw, angw = i, j, ub, bnd, ang
            i = i[:0]
        else:
            busy = ~free
            ii, jj, ubw, bw, angw = i[free], j[free], ub[free], bnd[free], ang[:, free]
            i, j, ub, bnd, ang = i[busy], j[busy], ub[busy], bnd[busy], ang[:, busy]
        ssum = speed[ii] + speed[jj]
        violations += int(np.count_nonzero(ssum > bw))
        keep = np.flatnonzero(ubw < ssum)
        if keep.size:
            ik, jk = ii[keep], jj[keep]
            sig = _sigma(angw[:, keep], d_t)
            v1 = np.take(state.v, ik, axis=1)
            v2 = np.take(state.v, jk, axis=1)
            v12 = v1 - v2
            vn = sig[0] * v12[0]
            for x in range(1, d_t):
                vn += sig[x] * v12[x]
            acc = np.flatnonzero(ubw[keep] < np.abs(vn))
            if acc.size:
                s1, s2 = _collide(model, state, ik[acc], jk[acc], sig[:, acc], vn[acc],
                                  v1[:, acc], v2[:, acc])
                accepted += acc.size
                vm = max(float(s1.max()), float(s2.max()))
                if vm > state.v_max:
                    state.v_max = vm
        if not flush and 0 < i.size <= m // 4:
            state.pending = (i, j, ub, bnd, ang)
            break
    return accepted, violations


def collide_pairs_loop(model: CollisionModel, state: ParticleState, rng: np.random.Generator,
                       m: int) -> tuple[int, int]:
    """Reference: the same step as :func:`collide_step` as a plain per-pair Python loop.

    Consumes the same random numbers in the same order, processes candidates sequentially and
    gives the same result up to round-off; used by the tests and the speed-up benchmark.
    """
    d_t = model.d_t
    i, j, u, ang = draw_candidates(rng, state.N, m, d_t)
    bound = state.bound
    a, b, k = model.abar, model.bbar, model.spin_factor
    v, w, speed = state.v, state.w, state.speed
    accepted = violations = 0
    vmax = state.v_max
    for c in range(m):
        p, q_ = int(i[c]), int(j[c])
        ubc = u[c] * bound
        ssum = speed[p] + speed[q_]
        if ssum > bound:
            violations += 1
        if not ubc < ssum:
            continue
        if d_t == 2:
            phi = 2.0 * math.pi * ang[0, c]
            sg = [math.cos(phi), math.sin(phi)]
        else:
            z = 2.0 * ang[0, c] - 1.0
            phi = 2.0 * math.pi * ang[1, c]
            r = math.sqrt(1.0 - z * z)
            sg = [r * math.cos(phi), r * math.sin(phi), z]
        v12 = [v[x, p] - v[x, q_] for x in range(d_t)]
        vn = sum(sg[x] * v12[x] for x in range(d_t))
        if not ubc < abs(vn):
            continue
        if vn < 0:
            sg = [-s for s in sg]
            vn = -vn
        if model.smooth:
            qv = [a * vn * sg[x] for x in range(d_t)]
        else:
            s12 = [0.5 * (w[x, p] + w[x, q_]) for x in range(w.shape[0])]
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
            for x in range(len(sxq)):
                w[x, p] -= k * sxq[x]
                w[x, q_] -= k * sxq[x]
        for x in range(d_t):
            v[x, p] -= qv[x]
            v[x, q_] += qv[x]
        speed[p] = math.sqrt(sum(v[x, p] ** 2 for x in range(d_t)))
        speed[q_] = math.sqrt(sum(v[x, q_] ** 2 for x in range(d_t)))
        vmax = max(vmax, speed[p], speed[q_])
        accepted += 1
    state.v_max = vmax
    return accepted, violations

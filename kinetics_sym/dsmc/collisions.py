"""Batched, vectorised Bird acceptance-rejection for inelastic rough hard disks and spheres.

Collision rule (thesis Sec. IRHS, Eqs. ``coll_rules_IRHS`` and ``red_coef_rest``), in units
m = sigma = 1 so that I = kappa/4::

    Q/m   = abar (sigma.v12) sigma + bbar [v12 - (sigma.v12) sigma - sigma x S12]
    v1,2' = v1,2 -/+ Q/m,     w1,2' = w1,2 - (2/kappa) sigma x Q
    abar  = (1+alpha)/2,      bbar = kappa/(1+kappa) (1+beta)/2,  S12 = (w1+w2)/2

Algorithm (thesis Sec. DSMC, Alg. ``DSMC_main``). A pair (i, j) collides with direction sigma at
the rate Theta(g.sigma) (g.sigma) d sigma, g = v_i - v_j; integrated over sigma this is
beta_1 |g| with beta_1 = int_{sigma.g>0} (sigma.g_hat) d sigma (2 for disks, pi for spheres).
So sigma is *sampled* from its normalised law (g.sigma)/(beta_1 |g|) for accepted pairs (exact,
no rejection on sigma), and only |g| is thinned:

1. lead: an event draws a lead i uniform in 0..N-1 and t1 = u1 v_m (v_m = the step's speed
   scale, the tracked v_max). The lead makes n = #{k >= 0: t1 + k v_m < |v_i|} trials, so the
   expected number of trials is exactly |v_i|/v_m for any speed. While |v_i| <= v_m this is
   0 or 1 (probability |v_i|/v_m, about <|v|>/v_max ~ 1/4); a lead faster than the scale of its
   event (a collision of the same step raised v_max) gets the extra trials as new events placed
   right behind it, with fresh partners, so no rate is ever capped;
2. pair test of each trial: partner j != i uniform, accepted iff u2 (|v_i| + |v_j|) < |g|.
   |v_i| + |v_j| >= |g| (triangle inequality), so this is a true probability for every pair.

Summed over both orderings a pair is accepted at (|v_i| + |v_j|)/v_m x |g|/(|v_i| + |v_j|) =
|g|/v_m per event: the plain scheme with the pair bound 2 v_m on |g|, whose time per event is
2/(N beta_1 2 v_m) in units of n sigma^(d_t-1) (engine). ``violations`` counts |g| >
|v_i| + |v_j| beyond round-off (impossible; kept as a check) and ``state.extra_trials`` the
trials added for leads above their event's scale.

Sigma given g: HD, sigma = c g_hat + s g_hat_perp with s = 2a - 1 uniform (density of the angle
~ cos), c = sqrt(1 - s^2); HS, sigma = (g_hat + u)/|g_hat + u| with u uniform on the sphere
(the cosine-weighted hemisphere about g_hat; one double split into 26 bits for u_z and 27 bits
for its azimuth), so that g.sigma = |g| |g_hat + u|/2 > 0.

Random numbers: three doubles per event drawn for the whole step at once, behind the
carried-over events. Row 0 gives the lead and u1 (i = floor(N U0), u1 = N U0 - i, a 36-bit
uniform independent of i), row 1 the partner and u2 (the same split with N - 1 and a skip over
i), row 2 the uniform a of sigma.

Batching without bias: events are processed in *waves*. An event is free when its lead does not
appear in an earlier event of the step (as lead or partner) and, if it makes a trial, neither
does its partner. Free events are evaluated together (no particle collides twice in one wave);
the others are deferred -- not dropped -- to the next wave or, without ``flush``, to the head of
the next step, keeping their order. A deferred event is therefore evaluated on exactly the state
the sequential per-pair loop :func:`kinetics_sym.dsmc.collisions_loop.collide_pairs_loop` would
see, and a step gives the sequential result for the same random numbers for every step size
(extra trials draw their partners when they are created, so the identity is exact as long as
none is needed).

State layout: one C-contiguous ``(k, N)`` float64 array ``X`` with component rows (v, w)
(k = d_t for smooth particles, d_t + d_r for rough ones); ``np.take(X, idx, axis=1)`` gathers all
components of a set of particles into a contiguous block in one call.
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.dsmc.pair_update import (
    SIGMA_NORM,
    CollisionModel,
    collide_block,
    sigma_from_uniform,
)

__all__ = [
    "SIGMA_NORM",
    "CollisionModel",
    "ParticleState",
    "collide_step",
    "first_slots",
    "refresh_bound",
    "sigma_from_uniform",
    "split_events",
]


class ParticleState:
    """Velocities and bookkeeping arrays of one replica.

    Attributes
    ----------
    X : ndarray, shape (k, N), C-contiguous
        Component rows (v, w): translational velocities in rows 0..d_t-1 and, for rough
        particles, angular velocities in rows d_t.. (simulation units, scaled by ``scale``);
        k = d_t (smooth) or d_t + d_r (rough). One ``np.take(X, idx, axis=1)`` gathers every
        component of a set of particles into a contiguous (k, n) block.
    v : ndarray view, shape (d_t, N)
        ``X[:d_t]`` (writable view, no copy).
    w : ndarray view, shape (d_r, N), or None
        ``X[d_t:]``; ``None`` for smooth particles (no rotational rows exist).
    speed : ndarray, shape (N,)
        |v_i|, maintained for colliders.
    stamp : ndarray, shape (N,), int32
        Scratch for the first-occurrence test of the waves (entries of the wave's particles are
        reset before use).
    v_max : float
        Upper bound of max_i |v_i|, raised after every wave, recomputed exactly on refresh.
    pending : tuple or None
        Events deferred to the head of the next step (see :func:`collide_step`).
    extra_trials : int
        Trials added for leads faster than their event's speed scale (cumulative).
    scale_fraction : float
        Speed scale of new events = scale_fraction x v_max (1: the exact maximum; < 1 makes
        every lead above the scale take extra trials, used by the tests of that path).
    """

    def __init__(self, v: np.ndarray, w: np.ndarray | None):
        v = np.asarray(v, dtype=float)
        self.d_t, self.N = v.shape
        self.d_r = 0 if w is None else int(np.shape(w)[0])
        self.X = np.empty((self.d_t + self.d_r, self.N))
        self.X[:self.d_t] = v
        if w is not None:
            self.X[self.d_t:] = w
        self.speed = np.empty(self.N)
        self.stamp = np.zeros(self.N, dtype=np.int32)
        self.pending = None
        self.extra_trials = 0
        self.scale_fraction = 1.0
        self._scratch = _Scratch()
        refresh_bound(self)

    @property
    def v(self) -> np.ndarray:
        return self.X[:self.d_t]

    @property
    def w(self) -> np.ndarray | None:
        return None if self.d_r == 0 else self.X[self.d_t:]

    @property
    def bound(self) -> float:
        """Pair bound B = 2 v_m of |v12| (v_m = scale_fraction v_max, the speed scale of new
        events) that sets the time of an event (simulation units)."""
        return 2.0 * self.v_max * self.scale_fraction

    def nbytes(self) -> int:
        """Bytes held per replica by the state arrays (X, speed, stamp)."""
        return self.X.nbytes + self.speed.nbytes + self.stamp.nbytes


def refresh_bound(state: ParticleState) -> None:
    """Recompute speeds and the exact v_max (O(N); after driving or rescaling)."""
    v = state.X[:state.d_t]
    np.sqrt(np.einsum("ij,ij->j", v, v), out=state.speed)
    state.v_max = float(state.speed.max())


def _scatter(state: ParticleState, idx: np.ndarray, block: np.ndarray) -> None:
    X = state.X
    for c in range(X.shape[0]):  # row by row: faster than X[:, idx] = block
        X[c][idx] = block[c]


def _speeds(block: np.ndarray, d_t: int) -> np.ndarray:
    v = block[:d_t]
    return np.sqrt(np.einsum("ij,ij->j", v, v))


def _collide(model: CollisionModel, state: ParticleState, ii, jj, sig, vn):
    """Apply the rule to pairs (ii, jj) with sigma (d_t, n) and sigma.v12 = vn of any sign."""
    sig = np.array(sig, dtype=float)
    vn = np.asarray(vn, dtype=float)
    sig = np.where(vn < 0.0, -sig, sig)
    xi = np.take(state.X, ii, axis=1)
    xj = np.take(state.X, jj, axis=1)
    collide_block(model, xi, xj, sig, np.abs(vn))
    _scatter(state, ii, xi)
    _scatter(state, jj, xj)
    s1, s2 = _speeds(xi, model.d_t), _speeds(xj, model.d_t)
    state.speed[ii] = s1
    state.speed[jj] = s2
    return s1, s2


_NO_SLOT = np.iinfo(np.int32).max


def first_slots(stamp: np.ndarray, flat: np.ndarray, slots: np.ndarray) -> None:
    """Set ``stamp[p]`` to the smallest slot k with ``flat[k] == p``, for every p in ``flat``.

    Order-free: ``np.minimum.at`` is unbuffered and its result does not depend on the order in
    which repeated indices are visited (a repeated-index assignment ``stamp[flat] = slots`` would
    rely on "last write wins", which NumPy does not guarantee). Entries of ``stamp`` not named in
    ``flat`` are left untouched.
    """
    stamp[flat] = _NO_SLOT
    np.minimum.at(stamp, flat, slots)


class _Scratch:
    """Reusable index arrays of the wave test (grown on demand)."""

    def __init__(self):
        self.cap = 0

    def ensure(self, n: int) -> None:
        if n > self.cap:
            self.cap = max(n, 2 * self.cap)
            self.slots = np.arange(2 * self.cap, dtype=np.int32)
            self.even = np.arange(0, 2 * self.cap, 2, dtype=np.int32)
            self.flat = np.empty(2 * self.cap, dtype=np.intp)


def split_events(x: np.ndarray, y: np.ndarray, i: np.ndarray, j: np.ndarray, n_p: int,
                 v_m: float) -> None:
    """Split one uniform per event into lead and u1, another into partner and u2 (in place).

    i = floor(N x) and x <- (N x - i) v_m = t1 (a 36-bit uniform independent of i, scaled);
    j = floor((N - 1) y), y <- (N - 1) y - j = u2, then j skips over i. ``i``, ``j`` are
    integer output arrays of the same length.
    """
    x *= n_p
    i[:] = x  # truncation = floor for x >= 0
    if n_p & (n_p - 1) == 0:  # U0 N can round up to N only when N is a power of two
        np.minimum(i, n_p - 1, out=i)
    x -= i
    x *= v_m
    y *= n_p - 1
    j[:] = y
    if (n_p - 1) & (n_p - 2) == 0:
        np.minimum(j, n_p - 2, out=j)
    y -= j
    j += j >= i


def _partners(u: np.ndarray, lead: np.ndarray, n_p: int) -> np.ndarray:
    """Partners j != lead, uniform in 0..N-1, from uniforms u."""
    y = u * (n_p - 1)
    j = y.astype(np.intp)
    np.minimum(j, n_p - 2, out=j)
    j += j >= lead
    return j


def _extra_events(rng, lead: np.ndarray, count: np.ndarray, n_p: int):
    """Extra trials (lead, always passing, fresh partner, u2, sigma uniform, no own scale)."""
    lead = np.repeat(lead, count)
    r = rng.random((3, lead.size))
    return (lead, _partners(r[0], lead, n_p), np.full(lead.size, -1.0), r[1], r[2],
            np.full(lead.size, np.inf))


def collide_step(model: CollisionModel, state: ParticleState, rng: np.random.Generator,
                 m: int, flush: bool = True) -> tuple[int, int]:
    """Run one step of m new events; returns (accepted collisions, bound violations).

    The speed scale v_m = v_max is fixed for the events drawn in this step (the step lasts
    M/(N beta_1 B/2) in time with B = 2 v_m; engine). Deferred events are evaluated in further
    waves; with ``flush=False`` only one wave is run when few are deferred, and they are carried
    over to the head of the next call (with their own scale), which preserves the sequential
    order and saves the fixed cost of the small trailing waves. Call with ``flush=True``
    (``m = 0`` is allowed) before the velocities are touched by anything else (driving,
    rescaling, observables).
    """
    d_t, n_p = model.d_t, state.N
    vm = state.v_max * state.scale_fraction
    pend, state.pending = state.pending, None
    n_old = 0 if pend is None else pend[0].size
    n_all = n_old + m
    # new events are drawn behind the carried ones (no concatenation of the big arrays)
    r = np.empty((3, n_all))
    if n_old:  # three fills consume the stream exactly like rng.random((3, m))
        for row in r:
            rng.random(out=row[n_old:])
    else:
        rng.random(out=r)
    i, j = np.empty(n_all, dtype=np.intp), np.empty(n_all, dtype=np.intp)
    t1, u2, ang = r[0], r[1], r[2]
    split_events(t1[n_old:], u2[n_old:], i[n_old:], j[n_old:], n_p, vm)
    scl = None  # per-event speed scales, only when they differ
    if pend is not None:
        i[:n_old], j[:n_old], t1[:n_old], u2[:n_old], ang[:n_old], pscl = pend
        if (pscl != vm).any():
            scl = np.full(n_all, vm)
            scl[:n_old] = pscl
    scr = state._scratch
    accepted = violations = 0
    stamp, speed, X = state.stamp, state.speed, state.X
    while i.size:
        n = i.size
        scr.ensure(n)
        # first-occurrence test over lead and partner slots (slot 2c: lead, 2c+1: partner)
        flat = scr.flat[:2 * n]
        flat[0::2] = i
        flat[1::2] = j
        first_slots(stamp, flat, scr.slots[:2 * n])
        even = scr.even[:n]
        lead_free = stamp[i] == even
        si = speed[i]
        pas = t1 < si
        pas &= lead_free
        act = np.flatnonzero(pas)
        ja = j[act]
        part_free = stamp[ja] == even[act] + 1
        defer = ~lead_free
        if not part_free.all():
            defer[act[~part_free]] = True
            act, ja = act[part_free], ja[part_free]
        extra = None
        if act.size:
            ia = i[act]
            sia = si[act]
            sa = vm if scl is None else scl[act]
            if state.v_max > np.min(sa):  # a lead may be faster than its event's scale
                over = np.flatnonzero(sia - t1[act] > sa)
                if over.size:
                    po = act[over]
                    so = sa if scl is None else sa[over]
                    cnt = np.ceil((sia[over] - t1[po]) / so).astype(np.intp) - 1
                    extra = (po, cnt, _extra_events(rng, ia[over], cnt, n_p))
                    state.extra_trials += int(cnt.sum())
            xa, xb = np.take(X, ia, axis=1), np.take(X, ja, axis=1)  # all rows at once
            g = xa[:d_t] - xb[:d_t]
            gn = np.sqrt(np.einsum("ij,ij->j", g, g))
            bnd = speed[ja]
            bnd += sia
            over = gn > bnd
            if over.any():  # only round-off can get here (triangle inequality)
                violations += int(np.count_nonzero(gn[over] > bnd[over] * (1.0 + 1e-12)))
            bnd *= u2[act]
            acc = np.flatnonzero(bnd < gn)
            if acc.size:
                ia, ja = ia[acc], ja[acc]
                xi, xj = np.take(xa, acc, axis=1), np.take(xb, acc, axis=1)
                sig, vn = sigma_from_uniform(np.take(g, acc, axis=1), gn[acc], ang[act[acc]], d_t)
                collide_block(model, xi, xj, sig, vn)
                _scatter(state, ia, xi)
                _scatter(state, ja, xj)
                s1, s2 = _speeds(xi, d_t), _speeds(xj, d_t)
                speed[ia] = s1
                speed[ja] = s2
                accepted += acc.size
                top = max(float(s1.max()), float(s2.max()))
                state.v_max = max(state.v_max, top)
        if extra is None and not defer.any():
            break
        d = np.flatnonzero(defer)
        cols = [i[d], j[d], t1[d], u2[d], ang[d], np.full(d.size, vm) if scl is None else scl[d]]
        if extra is not None:  # extra trials sit right behind their parent event
            po, cnt, ev = extra
            pos = np.repeat(np.searchsorted(d, po), cnt)
            cols = [np.insert(c, pos, e) for c, e in zip(cols, ev)]
        i, j, t1, u2, ang, s_ = cols
        scl = None if not (s_ != vm).any() else s_
        if not flush and i.size <= max(m, 1) // 4:
            state.pending = (i, j, t1, u2, ang, s_)
            break
    return accepted, violations

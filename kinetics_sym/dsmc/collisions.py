"""Batched, vectorised Bird acceptance-rejection for inelastic rough hard disks and spheres.

Collision rule (thesis Sec. IRHS, Eqs. ``coll_rules_IRHS`` and ``red_coef_rest``), in units
m = sigma = 1 so that I = kappa/4::

    Q/m   = abar (sigma.v12) sigma + bbar [v12 - (sigma.v12) sigma - sigma x S12]
    v1,2' = v1,2 -/+ Q/m,     w1,2' = w1,2 - (2/kappa) sigma x Q
    abar  = (1+alpha)/2,      bbar = kappa/(1+kappa) (1+beta)/2,  S12 = (w1+w2)/2

Algorithm (thesis Sec. DSMC, Alg. ``DSMC_main``, with the majorant thinned by speed). Per step,
M candidate events are drawn for *ordered* pairs: a lead i uniform in 0..N-1 and a partner j != i
uniform, with the step's bound v_m = v_max >= max_k |v_k|. With m_k = min(|v_k|, v_m) an event
is accepted in two stages:

1. lead thinning: u1 v_m < |v_i|, i.e. probability m_i/v_m (about <|v|>/v_max ~ 1/4 survive,
   and only their partners are ever read);
2. pair test: u2 (m_i + m_j) < |v12.sigma|, sigma uniform on a half circle/hemisphere.

Summed over the two orderings of a pair the acceptance rate is
(m_i + m_j)/v_m x |v12.sigma|/(m_i + m_j) = |v12.sigma|/v_m, exactly the rate of the plain
scheme with the pair bound B = 2 v_m (so the time of a step is unchanged). The bound is true iff
|v12.sigma| <= m_i + m_j; while every speed is <= v_m this is the triangle inequality. A speed can
exceed v_m only if a collision of the same step (or of the step a carried candidate was drawn in)
produced it; v_max is raised after every wave and recomputed exactly on rescaling or driving, and
a candidate with |v12.sigma| > m_i + m_j is counted as a violation (expected 0, also in the
heating Pidduck gas).

Random numbers: three doubles per event, drawn for the whole step at once (``rng.random``
filling a (3, M) block, behind the carried-over candidates). Row 0 gives the lead and u1
(i = floor(N U0), u1 = N U0 - i, a 36-bit uniform independent of i), row 1 the partner and u2
(the same split with N - 1 and a skip over i), row 2 sigma (see :func:`_sigma`: half circle or
hemisphere, since the rule is invariant under sigma -> -sigma; for HS the double is split into
26 bits for z and 27 bits for phi).

Batching without bias: candidates are processed in *waves*. A candidate is free when its lead
does not appear in an earlier candidate of the step (as lead or partner) and, if it survives
stage 1, neither does its partner. Free candidates are evaluated together (no particle collides
twice in one wave; a stage-1 failure touches nobody); the others are deferred -- not dropped -- to
the next wave or, without ``flush``, to the head of the next step, keeping their order. A
deferred candidate is therefore evaluated on exactly the state the sequential per-pair loop
:func:`collide_pairs_loop` would see, and a step gives the sequential result for the same random
numbers for every step size.

State layout: one C-contiguous ``(k, N)`` float64 array ``X`` with component rows (v, w)
(k = d_t for smooth particles, d_t + d_r for rough ones); ``np.take(X, idx, axis=1)`` gathers all
components of a set of particles into a contiguous block in one call (measured as fast as a
row gather from an (N, k) array, and the arithmetic then runs on contiguous rows).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = [
    "CollisionModel",
    "ParticleState",
    "collide_pairs_loop",
    "collide_step",
    "draw_candidates",
    "refresh_bound",
]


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
        Scratch for the first-occurrence test of the waves (never reset).
    v_max : float
        Upper bound of max_i |v_i|, raised after every wave, recomputed exactly on refresh.
    pending : tuple or None
        Candidates deferred to the head of the next step (see :func:`collide_step`).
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
        """Rate bound B = 2 v_max of |v12.sigma| (simulation units)."""
        return 2.0 * self.v_max

    def nbytes(self) -> int:
        """Bytes held per replica by the state arrays (X, speed, stamp)."""
        return self.X.nbytes + self.speed.nbytes + self.stamp.nbytes


def refresh_bound(state: ParticleState) -> None:
    """Recompute speeds and the exact v_max (O(N); after driving or rescaling)."""
    v = state.X[:state.d_t]
    np.sqrt(np.einsum("ij,ij->j", v, v), out=state.speed)
    state.v_max = float(state.speed.max())


def draw_candidates(rng: np.random.Generator, n: int, m: int, d_t: int, v_m: float):
    """Draw m candidate events: lead i, partner j != i, t1 = u1 v_m, u2 and sigma angles.

    One call ``rng.random((3, m))``; see the module docstring for the split of a double into an
    index and an independent uniform. Returns ``(i, j, t1, u2, a)`` (``a``: sigma uniforms).
    """
    r = rng.random((3, m))
    x = r[0]
    x *= n
    i = x.astype(np.intp)
    if n & (n - 1) == 0:  # U0 n can round up to n only when n is a power of two
        np.minimum(i, n - 1, out=i)
    x -= i
    x *= v_m
    y = r[1]
    y *= n - 1
    j = y.astype(np.intp)
    if (n - 1) & (n - 2) == 0:
        np.minimum(j, n - 2, out=j)
    y -= j
    j += j >= i
    return i, j, x, y, r[2]


_Z_LEVELS = float(2 ** 26)


def _sigma(a: np.ndarray, d_t: int) -> np.ndarray:
    """Unit vectors (d_t, n) uniform on the half circle (HD) or hemisphere (HS), y >= 0.

    ``a`` holds one uniform per event. The pair test uses |v12.sigma| and the collision rule is
    invariant under sigma -> -sigma (sigma is flipped so that sigma.v12 > 0), so a half-space of
    directions samples the same collisions as the full circle/sphere, and phi in [0, pi) lets
    sin(phi) = sqrt(1 - cos^2(phi)). HD: phi = pi a. HS: the 53-bit uniform is split into
    k = floor(2^26 a) and f = 2^26 a - k (exactly independent, 26 and 27 bits); z is the midpoint
    (2k + 1)/2^26 - 1 of one of 2^26 equal bins of [-1, 1] and phi = pi f.
    """
    n = a.shape[0]
    sig = np.empty((d_t, n))
    c, s_ = sig[0], sig[1]
    if d_t == 2:
        np.multiply(a, math.pi, out=c)
    else:
        z = sig[2]
        np.multiply(a, _Z_LEVELS, out=c)
        np.floor(c, out=z)
        c -= z
        c *= math.pi
        z *= 2.0 / _Z_LEVELS
        z += 1.0 / _Z_LEVELS - 1.0
    np.cos(c, out=c)
    np.multiply(c, c, out=s_)
    np.subtract(1.0, s_, out=s_)
    np.sqrt(s_, out=s_)
    if d_t == 3:
        r = z * z
        np.subtract(1.0, r, out=r)
        np.sqrt(r, out=r)
        sig[:2] *= r
    return sig


def _collide_block(model: CollisionModel, xi: np.ndarray, xj: np.ndarray, sig: np.ndarray,
                   vn: np.ndarray) -> None:
    """Apply the IRHS rule in place to gathered component blocks ``xi``, ``xj`` (k, n).

    Pairs must be disjoint. ``vn`` = sigma.v12 (any sign); sigma (d_t, n) is flipped in place
    where vn < 0 so that sigma.v12 > 0.
    """
    d_t = model.d_t
    a, b = model.abar, model.bbar
    neg = vn < 0.0
    np.negative(sig, out=sig, where=neg)
    avn = np.abs(vn)
    v1, v2 = xi[:d_t], xj[:d_t]
    if model.smooth:
        avn *= a
        q = sig * avn
    else:
        g = v1 - v2
        w1, w2 = xi[d_t:], xj[d_t:]
        s12 = w1 + w2
        s12 *= 0.5
        # q = (a - b) |vn| sigma + b (v12 - sigma x S12)
        if d_t == 2:
            s = s12[0]
            g[0] -= sig[1] * s
            g[1] += sig[0] * s
        else:
            g[0] -= sig[1] * s12[2] - sig[2] * s12[1]
            g[1] -= sig[2] * s12[0] - sig[0] * s12[2]
            g[2] -= sig[0] * s12[1] - sig[1] * s12[0]
        g *= b
        avn *= a - b
        q = sig * avn
        q += g
        k = model.spin_factor
        if d_t == 2:
            sxq = sig[0] * q[1]
            sxq -= sig[1] * q[0]
            sxq *= k
            w1[0] -= sxq
            w2[0] -= sxq
        else:
            sxq = np.empty_like(q)
            np.multiply(sig[1], q[2], out=sxq[0])
            sxq[0] -= sig[2] * q[1]
            np.multiply(sig[2], q[0], out=sxq[1])
            sxq[1] -= sig[0] * q[2]
            np.multiply(sig[0], q[1], out=sxq[2])
            sxq[2] -= sig[1] * q[0]
            sxq *= k
            w1 -= sxq
            w2 -= sxq
    v1 -= q
    v2 += q


def _scatter(state: ParticleState, idx: np.ndarray, block: np.ndarray) -> None:
    X = state.X
    for c in range(X.shape[0]):
        X[c][idx] = block[c]


def _speeds(block: np.ndarray, d_t: int) -> np.ndarray:
    v = block[:d_t]
    return np.sqrt(np.einsum("ij,ij->j", v, v))


def _collide(model: CollisionModel, state: ParticleState, ii, jj, sig, vn, v1=None, v2=None):
    """Apply the rule to pairs (ii, jj) with sigma (d_t, n) and sigma.v12 = vn (tests)."""
    xi = np.take(state.X, ii, axis=1)
    xj = np.take(state.X, jj, axis=1)
    _collide_block(model, xi, xj, np.array(sig, dtype=float), np.asarray(vn, dtype=float))
    _scatter(state, ii, xi)
    _scatter(state, jj, xj)
    s1, s2 = _speeds(xi, model.d_t), _speeds(xj, model.d_t)
    state.speed[ii] = s1
    state.speed[jj] = s2
    return s1, s2


class _Scratch:
    """Reusable index arrays of the wave test (grown on demand)."""

    def __init__(self):
        self.cap = 0

    def ensure(self, n: int) -> None:
        if n > self.cap:
            self.cap = max(n, 2 * self.cap)
            self.rev = np.arange(2 * self.cap - 1, -1, -1, dtype=np.int32)
            self.even = np.arange(0, 2 * self.cap, 2, dtype=np.int32)
            self.flat = np.empty(2 * self.cap, dtype=np.intp)


def collide_step(model: CollisionModel, state: ParticleState, rng: np.random.Generator,
                 m: int, flush: bool = True) -> tuple[int, int]:
    """Run one step of m new candidate events; returns (accepted collisions, bound violations).

    The bound v_m = v_max is fixed for the events drawn in this step (the step lasts
    M/(N Omega B/4) in time with B = 2 v_m). Deferred candidates are evaluated in further waves;
    with ``flush=False`` only one wave is run and the deferred candidates are carried over to the
    head of the next call (with their own bound), which preserves the sequential order and saves
    the fixed cost of the small trailing waves. Call with ``flush=True`` (``m = 0`` is allowed)
    before the velocities are touched by anything else (driving, rescaling, observables).
    """
    d_t, n_p = model.d_t, state.N
    vm = state.v_max
    pend, state.pending = state.pending, None
    n_old = 0 if pend is None else pend[0].size
    n_all = n_old + m
    # new candidates are drawn behind the carried ones (no concatenation of the big arrays);
    # three fills consume the stream exactly like rng.random((3, m)) in draw_candidates
    r = np.empty((3, n_all))
    for row in r:
        rng.random(out=row[n_old:])
    i, j = np.empty(n_all, dtype=np.intp), np.empty(n_all, dtype=np.intp)
    t1, u2, ang = r[0], r[1], r[2]
    x, y = t1[n_old:], u2[n_old:]
    x *= n_p
    i[n_old:] = x  # truncation = floor for x >= 0
    if n_p & (n_p - 1) == 0:  # U0 N can round up to N only when N is a power of two
        np.minimum(i, n_p - 1, out=i)
    x -= i[n_old:]
    x *= vm
    y *= n_p - 1
    jn = j[n_old:]
    jn[:] = y
    if (n_p - 1) & (n_p - 2) == 0:
        np.minimum(jn, n_p - 2, out=jn)
    y -= jn
    jn += jn >= i[n_old:]
    bnd = None  # per-candidate bounds, built only when a speed may exceed one
    pbnd = None
    if pend is not None:
        i[:n_old], j[:n_old], t1[:n_old], u2[:n_old], ang[:n_old], pbnd = pend
    scr = state._scratch
    accepted = violations = 0
    stamp, speed, X = state.stamp, state.speed, state.X
    V, W, rough = X[:d_t], X[d_t:], X.shape[0] > d_t
    full_rows = 0 < X.shape[0] - d_t < d_t
    bmin = vm if pbnd is None else min(vm, float(pbnd.min()))
    while i.size:
        n = i.size
        scr.ensure(n)
        # first-occurrence test over lead and partner slots (slot 2c: lead, 2c+1: partner)
        flat = scr.flat[:2 * n]
        flat[0::2] = i
        flat[1::2] = j
        stamp[flat[::-1]] = scr.rev[2 * (scr.cap - n):]  # last write = smallest slot wins
        even = scr.even[:n]
        lead_free = stamp[i] == even
        si = speed[i]
        # a speed can exceed a candidate's bound only once v_max has risen above it; counted
        # once per candidate, when it is evaluated (its lead is free)
        check = state.v_max > bmin
        if check and bnd is None:
            bnd = np.full(n, vm)
            if pbnd is not None:
                bnd[:n_old] = pbnd
        pas = t1 < si
        pas &= lead_free
        act = np.flatnonzero(pas)
        ja = j[act]
        part_free = stamp[ja] == even[act] + 1
        defer = ~lead_free
        if not part_free.all():
            defer[act[~part_free]] = True
            act, ja = act[part_free], ja[part_free]
        if act.size:
            ia = i[act]
            sj = speed[ja]
            sia = si[act]
            if check:  # some speed may exceed its bound: use min(|v|, bound), see docstring
                ba = vm if bnd is None else bnd[act]
                np.minimum(sj, ba, out=sj)
                np.minimum(sia, ba, out=sia)
            if full_rows:  # few rotational rows (HD): gather everything once
                xa, xb = np.take(X, ia, axis=1), np.take(X, ja, axis=1)
                vi, vj = xa[:d_t], xb[:d_t]
            else:
                vi = np.take(V, ia, axis=1)
                vj = np.take(V, ja, axis=1)
            sig = _sigma(ang[act], d_t)
            g = vi - vj
            g *= sig
            vn = g.sum(axis=0)
            sj += sia
            avn = np.abs(vn)
            if check:
                violations += int(np.count_nonzero(avn > sj))
            sj *= u2[act]
            acc = np.flatnonzero(sj < avn)
            if acc.size:
                ia, ja = ia[acc], ja[acc]
                if full_rows:
                    xi, xj = xa[:, acc], xb[:, acc]
                elif rough:  # angular velocities are gathered for accepted pairs only
                    xi = np.concatenate((vi[:, acc], np.take(W, ia, axis=1)))
                    xj = np.concatenate((vj[:, acc], np.take(W, ja, axis=1)))
                else:
                    xi, xj = vi[:, acc], vj[:, acc]
                _collide_block(model, xi, xj, sig[:, acc], vn[acc])
                _scatter(state, ia, xi)
                _scatter(state, ja, xj)
                s1, s2 = _speeds(xi, d_t), _speeds(xj, d_t)
                speed[ia] = s1
                speed[ja] = s2
                accepted += acc.size
                top = max(float(s1.max()), float(s2.max()))
                state.v_max = max(state.v_max, top)
        if not defer.any():
            break
        d = np.flatnonzero(defer)
        i, j, t1, u2, ang = i[d], j[d], t1[d], u2[d], ang[d]
        if bnd is not None:
            bnd = bnd[d]
        elif pbnd is not None:
            bnd = np.full(d.size, vm)
            old = d < n_old
            bnd[old] = pbnd[d[old]]
        pbnd, n_old = None, 0
        if not flush and i.size <= max(m, 1) // 4:
            state.pending = (i, j, t1, u2, ang, np.full(d.size, vm) if bnd is None else bnd)
            break
    return accepted, violations


def collide_pairs_loop(model: CollisionModel, state: ParticleState, rng: np.random.Generator,
                       m: int) -> tuple[int, int]:
    """Reference: the same step as :func:`collide_step` as a plain per-pair Python loop.

    Consumes the same random numbers (:func:`draw_candidates`), processes candidates
    sequentially and gives the same result up to round-off; used by the tests and as the
    baseline of the speed-up benchmark.
    """
    d_t = model.d_t
    vm = state.v_max
    i, j, t1, u2, ang = draw_candidates(rng, state.N, m, d_t, vm)
    a, b, k = model.abar, model.bbar, model.spin_factor
    X, speed = state.X, state.speed
    rough = not model.smooth
    accepted = violations = 0
    vmax = state.v_max
    for c in range(m):
        p, q_ = int(i[c]), int(j[c])
        sp = speed[p]
        if not t1[c] < sp:
            continue
        mp, mq = min(sp, vm), min(speed[q_], vm)
        ac = float(ang[c])  # half circle / hemisphere, see _sigma
        if d_t == 2:
            cp = math.cos(math.pi * ac)
            sg = [cp, math.sqrt(1.0 - cp * cp)]
        else:
            wz = ac * _Z_LEVELS
            kz = math.floor(wz)
            cp = math.cos(math.pi * (wz - kz))
            z = kz * (2.0 / _Z_LEVELS) + (1.0 / _Z_LEVELS - 1.0)
            r = math.sqrt(1.0 - z * z)
            sg = [r * cp, r * math.sqrt(1.0 - cp * cp), z]
        xp, xq = X[:, p], X[:, q_]
        v12 = [xp[x] - xq[x] for x in range(d_t)]
        vn = sum(sg[x] * v12[x] for x in range(d_t))
        if abs(vn) > mp + mq:
            violations += 1
        if not u2[c] * (mp + mq) < abs(vn):
            continue
        if vn < 0:
            sg = [-s for s in sg]
            vn = -vn
        if not rough:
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
        speed[p] = math.sqrt(sum(xp[x] ** 2 for x in range(d_t)))
        speed[q_] = math.sqrt(sum(xq[x] ** 2 for x in range(d_t)))
        vmax = max(vmax, speed[p], speed[q_])
        accepted += 1
    state.v_max = vmax
    return accepted, violations

"""Numba kernel: exact piecewise propagation of eq. (6), with tangent dynamics.

Within a contact state the solution is x(t) = x_p(t) + exp(A s)(x0 − x_p(t0)), so a
sample step of length h = T/N is one 4×4 matrix product (no truncation error).  A
step that may cross δ = ±b is re-done in modal form, x_p + Re(V e^{Λs} V⁻¹ (x0 − x_p)),
where the crossing instant is a root of a scalar sum of exponentials, located to
machine precision.  Grazing within a step is caught from a cubic Hermite bound.

All phases are kept as (sample index mod N, offset) so that long runs do not lose
digits in ωt.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .lyapunov import qr_reorthonormalize

BACK, FREE, DRIVE = 0, 1, 2
MAX_CROSSINGS_PER_STEP = 16
BLOWUP_M = 1.0  # |δ| beyond a metre is not a gear any more: report failure


@njit(cache=True, inline="always")
def _region(delta, b):
    if delta > b:
        return DRIVE
    if delta < -b:
        return BACK
    return FREE


# Modal form: x(s) = x_p + Σ_m w_m Re(V[:, j_m] e^{λ_j s} z_j) over one representative j_m of
# each real eigenvalue (w = 1) or conjugate pair (w = 2): half the complex exponentials.

@njit(cache=True)
def _modal_coeffs(tab, r, x, phase, z):
    """z_j ← (V⁻¹ (x − x_p(phase)))_j for the representative modes of region r."""
    c, s = math.cos(phase), math.sin(phase)
    y0 = x[0] - (tab.xc[r, 0] + tab.xh_re[r, 0] * c - tab.xh_im[r, 0] * s)
    y1 = x[1] - (tab.xc[r, 1] + tab.xh_re[r, 1] * c - tab.xh_im[r, 1] * s)
    y2 = x[2] - (tab.xc[r, 2] + tab.xh_re[r, 2] * c - tab.xh_im[r, 2] * s)
    y3 = x[3] - (tab.xc[r, 3] + tab.xh_re[r, 3] * c - tab.xh_im[r, 3] * s)
    for m in range(tab.n_modes[r]):
        j = tab.mode[r, m]
        z[m] = tab.Vinv[r, j, 0] * y0 + tab.Vinv[r, j, 1] * y1 + tab.Vinv[r, j, 2] * y2 + tab.Vinv[r, j, 3] * y3


@njit(cache=True)
def _delta_at(tab, r, z, phase0, s):
    """(δ, δ̇) at offset s from a start with modal coefficients z and phase0."""
    ph = phase0 + tab.omega * s
    c, sn = math.cos(ph), math.sin(ph)
    d = tab.dc[r] + tab.dh_re[r] * c - tab.dh_im[r] * sn - tab.em - tab.er * math.sin(ph + tab.phi)
    v = tab.vh_re[r] * c - tab.vh_im[r] * sn - tab.er * tab.omega * math.cos(ph + tab.phi)
    for m in range(tab.n_modes[r]):
        j = tab.mode[r, m]
        ez = np.exp(tab.lam[r, j] * s) * z[m]
        d += tab.weight[r, m] * (tab.cdV[r, j] * ez).real
        v += tab.weight[r, m] * (tab.cvV[r, j] * ez).real
    return d, v


@njit(cache=True)
def _propagate(tab, r, z, phase0, s, out, E, tangent):
    """out ← x(s) in region r; with tangent also E ← exp(A_r s) (same exponentials)."""
    ph = phase0 + tab.omega * s
    c, sn = math.cos(ph), math.sin(ph)
    for i in range(4):
        out[i] = tab.xc[r, i] + tab.xh_re[r, i] * c - tab.xh_im[r, i] * sn
    if tangent:
        E[:, :] = 0.0
    for m in range(tab.n_modes[r]):
        j = tab.mode[r, m]
        w = tab.weight[r, m]
        e = np.exp(tab.lam[r, j] * s)
        ez = e * z[m]
        for i in range(4):
            out[i] += w * (tab.V[r, i, j] * ez).real
        if tangent:
            for i in range(4):
                vi = w * tab.V[r, i, j] * e
                for k in range(4):
                    E[i, k] += (vi * tab.Vinv[r, j, k]).real


@njit(cache=True)
def _root(tab, r, z, phase0, thr, a, fa, c, fc, s):
    """Root of δ(s) − thr in [a, c] (sign change given) from the first guess s: Newton on
    the exact δ, δ̇, falling back to bisection whenever a step leaves the bracket."""
    ftol = 1e-14 * (tab.er + tab.b + abs(tab.em))
    if not (a < s < c):
        s = (a * fc - c * fa) / (fc - fa)
    for _ in range(60):
        fs, vs = _delta_at(tab, r, z, phase0, s)
        fs -= thr
        if abs(fs) <= ftol:
            return s
        if (fs > 0) == (fa > 0):
            a, fa = s, fs
        else:
            c, fc = s, fs
        if c - a < 1e-13 * tab.h:
            break
        s_new = s - fs / vs if vs != 0.0 else 0.5 * (a + c)
        s = s_new if a < s_new < c else 0.5 * (a + c)
    return c


@njit(cache=True, inline="always")
def _hermite_min(g0, gv0, g1, gv1):
    """Minimum over the step of the cubic Hermite interpolant of g (gv = dg/du, u in [0, 1])."""
    worst, worst_u = min(g0, g1), 0.0 if g0 < g1 else 1.0
    if gv0 < 0.0 and gv1 > 0.0:
        for m in range(1, 16):
            u = m / 16.0
            gu = ((2 * u**3 - 3 * u**2 + 1) * g0 + (u**3 - 2 * u**2 + u) * gv0
                  + (-2 * u**3 + 3 * u**2) * g1 + (u**3 - u**2) * gv1)
            if gu < worst:
                worst, worst_u = gu, u
    return worst, worst_u


@njit(cache=True, inline="always")
def _hermite(u, g0, gv0, g1, gv1):
    return ((2 * u**3 - 3 * u**2 + 1) * g0 + (u**3 - 2 * u**2 + u) * gv0
            + (-2 * u**3 + 3 * u**2) * g1 + (u**3 - u**2) * gv1)


@njit(cache=True)
def _hermite_root(g0, gv0, g1, gv1):
    """First root in (0, 1] of the cubic Hermite interpolant of g (g0 > 0 > g1), by a
    16-point scan and bisection: (guess, upper end of its sign-change cell).  Within
    O(h⁴) of the exact first crossing, so Newton on the exact δ needs one or two steps."""
    lo, hi = 0.0, 1.0
    for m in range(1, 17):
        u = m / 16.0
        if _hermite(u, g0, gv0, g1, gv1) < 0.0:
            lo, hi = (m - 1) / 16.0, u
            break
    top = hi
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        if _hermite(mid, g0, gv0, g1, gv1) < 0.0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi), top


@njit(cache=True, inline="always")
def _graze_suspect(r, b, d0, v0, d1, v1, h):
    """Could δ touch a boundary of region r inside a step that ends in region r?"""
    margin = 0.05 * h * (abs(v0) + abs(v1))
    for k in range(2):
        if r == DRIVE:
            thr, sign = b, 1.0
        elif r == BACK:
            thr, sign = -b, -1.0
        else:
            thr, sign = (b, -1.0) if k == 0 else (-b, 1.0)
        if (r != FREE and k == 1):
            break
        worst, _ = _hermite_min(sign * (d0 - thr), sign * v0 * h, sign * (d1 - thr), sign * v1 * h)
        if worst < margin:
            return True
    return False


@njit(cache=True)
def _first_crossing(tab, r, z, phase0, length, d0, v0):
    """Earliest s in (0, length] where δ leaves region r; returns (s, new_region) or (-1, r)."""
    b = tab.b
    d1, v1 = _delta_at(tab, r, z, phase0, length)
    best_s = -1.0
    best_r = r
    # thresholds bounding region r and the region entered through each
    for k in range(2):
        if r == DRIVE:
            if k == 1:
                break
            thr, sign, nr = b, 1.0, (FREE if b > 0.0 else BACK)  # stay while sign*(δ−thr) > 0
        elif r == BACK:
            if k == 1:
                break
            thr, sign, nr = -b, -1.0, (FREE if b > 0.0 else DRIVE)
        else:
            if k == 0:
                thr, sign, nr = b, -1.0, DRIVE
            else:
                thr, sign, nr = -b, 1.0, BACK
        g0 = sign * (d0 - thr)
        g1 = sign * (d1 - thr)
        s_hit = -1.0
        if g1 < 0.0:
            u, top = _hermite_root(g0, sign * v0 * length, g1, sign * v1 * length)
            s_top, f_top = length, d1 - thr
            if top < 1.0:
                f_cell = _delta_at(tab, r, z, phase0, top * length)[0] - thr
                if sign * f_cell < 0.0:
                    s_top, f_top = top * length, f_cell
            s_hit = _root(tab, r, z, phase0, thr, 0.0, d0 - thr, s_top, f_top, u * length)
        else:
            # grazing: does the Hermite cubic through (d0, v0), (d1, v1) dip near the threshold?
            worst, worst_u = _hermite_min(g0, sign * v0 * length, g1, sign * v1 * length)
            # (a dip to the wrong side inside the step: its bottom brackets the first root)
            if worst < 0.05 * length * (abs(v0) + abs(v1)) and 0.0 < worst_u < 1.0:
                sm = worst_u * length
                dm = _delta_at(tab, r, z, phase0, sm)[0]
                if sign * (dm - thr) < 0.0:
                    s_hit = _root(tab, r, z, phase0, thr, 0.0, d0 - thr, sm, dm - thr, 0.5 * sm)
        if s_hit >= 0.0 and (best_s < 0.0 or s_hit < best_s):
            best_s, best_r = s_hit, nr
    return best_s, best_r


@njit(cache=True)
def _extremum(tab, r, z, phase0, length, v_start, stats):
    """Locate the zero of δ̇ in (0, length) (sign change given) by bisection on the exact
    modal form and widen [stats[2], stats[3]] = [δmin, δmax] by δ there."""
    sa, sb, fa = 0.0, length, v_start
    while sb - sa > 1e-13 * tab.h:
        sm = 0.5 * (sa + sb)
        if (_delta_at(tab, r, z, phase0, sm)[1] > 0) == (fa > 0):
            sa = sm
        else:
            sb = sm
    d = _delta_at(tab, r, z, phase0, 0.5 * (sa + sb))[0]
    stats[2] = min(stats[2], d)
    stats[3] = max(stats[3], d)


@njit(cache=True, inline="always")
def _matmul_into(A, Y, tmp):
    """Y ← A Y for 4×4 (explicit loops: BLAS call overhead dominates at this size)."""
    for i in range(4):
        for k in range(4):
            acc = 0.0
            for j in range(4):
                acc += A[i, j] * Y[j, k]
            tmp[i, k] = acc
    for i in range(4):
        for k in range(4):
            Y[i, k] = tmp[i, k]


@njit(cache=True)
def _rhs_region(tab, r, x, phase, out):
    c, s = math.cos(phase), math.sin(phase)
    for i in range(4):
        acc = tab.g[r, i] + tab.gh_re[r, i] * c - tab.gh_im[r, i] * s
        for j in range(4):
            acc += tab.A[r, i, j] * x[j]
        out[i] = acc


@njit(cache=True)
def _saltation(tab, r_old, r_new, x, phase, v, Y):
    """Y ← S Y at a crossing where the vector field jumps (contact-only mesh damping)."""
    f_old = np.empty(4)
    f_new = np.empty(4)
    _rhs_region(tab, r_old, x, phase, f_old)
    _rhs_region(tab, r_new, x, phase, f_new)
    cd = np.array([tab.rb1, -tab.rb2, 0.0, 0.0])
    Yn = Y.copy()
    for i in range(4):
        for k in range(4):
            acc = 0.0
            for j in range(4):
                acc += cd[j] * Y[j, k]
            Yn[i, k] = Y[i, k] + (f_new[i] - f_old[i]) * acc / v
    Y[:, :] = Yn


@njit(cache=True)
def run(tab, x, n0, region, nsteps, Y, log_r, qr_every, record, samples, poincare, cum_log,
        stats):
    """Advance nsteps sample steps from global step n0 (t = n0·h).

    x (4,), Y (4,4), log_r (4,) are updated in place; a Y of shape (0, 0) skips the tangent
    dynamics, qr_every = 0 propagates Y without re-orthonormalisation (monodromy).  Every
    mesh-period end stores the state in poincare[j] and log_r in cum_log[j].  With record,
    samples[i] holds the state at the start of step i (t = (n0 + i)·h) and stats
    accumulates [drive onsets, back onsets, δmin, δmax, visited BACK, visited FREE,
    visited DRIVE].  Returns (region, status): status 0 ok, 1 non-finite or diverging
    state, 2 too many contact switches within one step.
    """
    N = tab.N
    h = tab.h
    cd0, cd1 = tab.rb1, -tab.rb2
    tangent = Y.shape[0] == 4
    xn = np.empty(4)
    xs = np.empty(4)
    x_start = np.empty(4)
    E = np.empty((4, 4))
    Ytmp = np.empty((4, 4))
    z = np.empty(4, dtype=np.complex128)
    jp = 0
    for i in range(nsteps):
        n = n0 + i
        k = n % N
        phase0 = 2.0 * math.pi * k / N
        r = region
        for a in range(4):
            x_start[a] = x[a]
        # fast path: whole step inside region r
        for a in range(4):
            acc = tab.xp[r, k + 1, a]
            for bb in range(4):
                acc += tab.Phi[r, a, bb] * (x[bb] - tab.xp[r, k, bb])
            xn[a] = acc
        d0 = cd0 * x[0] + cd1 * x[1] - tab.e[k]
        v0 = cd0 * x[2] + cd1 * x[3] - tab.edot[k]
        d1 = cd0 * xn[0] + cd1 * xn[1] - tab.e[k + 1]
        v1 = cd0 * xn[2] + cd1 * xn[3] - tab.edot[k + 1]
        suspect = _region(d1, tab.b) != r or _graze_suspect(r, tab.b, d0, v0, d1, v1, h)
        if not suspect:
            for a in range(4):
                x[a] = xn[a]
            if tangent:
                _matmul_into(tab.Phi[r], Y, Ytmp)
        else:
            s = 0.0
            for a in range(4):
                xs[a] = x[a]
            dd, vv = d0, v0
            crossings = 0
            while True:
                ph = phase0 + tab.omega * s
                _modal_coeffs(tab, r, xs, ph, z)
                sc, nr = _first_crossing(tab, r, z, ph, h - s, dd, vv)
                if record:  # an extremum inside this piece of the step
                    piece = h - s if sc < 0.0 else sc
                    if vv * _delta_at(tab, r, z, ph, piece)[1] < 0.0:
                        _extremum(tab, r, z, ph, piece, vv, stats)
                if sc < 0.0:
                    _propagate(tab, r, z, ph, h - s, xs, E, tangent)
                    if tangent:
                        _matmul_into(E, Y, Ytmp)
                    break
                _propagate(tab, r, z, ph, sc, xs, E, tangent)
                if tangent:
                    _matmul_into(E, Y, Ytmp)
                s += sc
                ph = phase0 + tab.omega * s
                dd = cd0 * xs[0] + cd1 * xs[1] - tab.em - tab.er * math.sin(ph + tab.phi)
                vv = cd0 * xs[2] + cd1 * xs[3] - tab.er * tab.omega * math.cos(ph + tab.phi)
                if tangent and tab.contact_damping and vv != 0.0:
                    _saltation(tab, r, nr, xs, ph, vv, Y)
                if record:
                    if nr == DRIVE:
                        stats[0] += 1.0
                    elif nr == BACK:
                        stats[1] += 1.0
                    stats[4 + nr] = 1.0
                r = nr
                crossings += 1
                if crossings > MAX_CROSSINGS_PER_STEP:
                    return region, 2
            for a in range(4):
                x[a] = xs[a]
            region = r
            d1 = cd0 * x[0] + cd1 * x[1] - tab.e[k + 1]
            v1 = cd0 * x[2] + cd1 * x[3] - tab.edot[k + 1]
        if not (abs(d1) < BLOWUP_M and math.isfinite(v1)):
            return region, 1
        if record:
            for a in range(4):
                samples[i, a] = x_start[a]
            stats[4 + region] = 1.0
            if d1 < stats[2]:
                stats[2] = d1
            if d1 > stats[3]:
                stats[3] = d1
            # exact interior extremum: δ̇ changes sign within a single-region step
            if v0 * v1 < 0.0 and not suspect:
                _modal_coeffs(tab, region, x_start, phase0, z)
                _extremum(tab, region, z, phase0, h, v0, stats)
        if tangent and qr_every > 0 and ((n + 1) % qr_every == 0 or (k + 1) == N):
            qr_reorthonormalize(Y, log_r)
        if k + 1 == N:
            if jp < poincare.shape[0]:
                for a in range(4):
                    poincare[jp, a] = x[a]
                    cum_log[jp, a] = log_r[a]
            jp += 1
    return region, 0

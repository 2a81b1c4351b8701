"""Numba kernel: exact piecewise propagation of eq. (6), with tangent dynamics.

Within a contact state the solution is x(t) = x_p(t) + exp(A s)(x0 − x_p(t0)), so a
sample step of length h = T/N is one matrix-vector product (no truncation error).  A
step that may leave its contact state is re-done in modal form,
x_p + Re(V e^{Λs} V⁻¹ (x0 − x_p)), where crossings of δ = ±b and extrema of δ are roots
of short sums of exponentials, located to machine precision.

Python API (everything a caller needs; the compiled loop ``_run`` stays private):

``build_tables(pair, samples_per_period) -> Tables``
    everything the loop needs for one gear pair and step size;
``propagate(tab, x, n0, region, periods) -> Flow``
    advance whole mesh periods, stroboscopic points included;
``monodromy(tab, x, n0, region, periods) -> Flow``
    the same with the Jacobian of the flow (saltation matrices included);
``benettin(tab, x, n0, region, periods, Y, log_r, qr_every) -> Flow``
    tangent dynamics with QR re-orthonormalisation (Lyapunov spectrum);
``record_window(tab, x, n0, region, periods) -> Window``
    samples, exact DTE extremes, contact onsets and visited contact states.

Phases are kept as (sample index mod N, offset) so long runs do not lose digits in ωt.
The state may have any small dimension nx (4 for eq. (6): [θ1, θ2, θ̇1, θ̇2]); δ = cd·x − e
and δ̇ = cv·x − ė.
"""
from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
import scipy.linalg
from numba import njit

from . import model
from .lyapunov import qr_reorthonormalize
from .model import BACK, DRIVE, FREE

MAX_CROSSINGS_PER_STEP = 16  # a step is ≤ 1/16 of the fastest period: more is a numerical failure
BLOWUP_M = 1.0  # |δ| beyond a metre is not a gear any more: report failure
OK, DIVERGED, TOO_MANY_SWITCHES = 0, 1, 2
STATUS_MESSAGES = {
    DIVERGED: "numerical failure: non-finite or diverging state (|δ| > 1 m)",
    TOO_MANY_SWITCHES: f"numerical failure: more than {MAX_CROSSINGS_PER_STEP} contact switches within one sample step",
}


class Tables(NamedTuple):
    """Precomputed data of one gear pair for the compiled loop. The first index is the
    linear system, stage·3 + contact state (BACK, FREE, DRIVE; stage: of the mesh-stiffness
    wave, 0 only without it); k indexes the sample instant t = k·h in the mesh period."""

    N: int                 # samples (steps) per mesh period
    h: float               # step length (s)
    omega: float           # mesh angular frequency ω (rad/s)
    em: float              # mean transmission error (m)
    er: float              # transmission-error amplitude (m)
    phi: float             # transmission-error phase (rad)
    b: float               # backlash, half-width of the dead zone (m)
    contact_damping: int   # 1: c_m acts only in contact, so crossings need a saltation matrix
    cd: np.ndarray         # (nx,) δ = cd·x − e
    cv: np.ndarray         # (nx,) δ̇ = cv·x − ė
    stage_of_step: np.ndarray  # (N,) stiffness stage at the start of step k
    switch_k: int          # step within which the stage changes (two pairs → one), −1: none
    switch_s: float        # offset of that change within the step (s)
    A: np.ndarray          # (3, nx, nx) system matrix per contact state
    g: np.ndarray          # (3, nx) constant forcing
    gh_re: np.ndarray      # (3, nx) harmonic forcing: Re(ĝ e^{iωt}) = gh_re cos − gh_im sin
    gh_im: np.ndarray
    Phi: np.ndarray        # (3, nx, nx) exp(A h)
    lam: np.ndarray        # (3, nx) eigenvalues of A (complex)
    V: np.ndarray          # (3, nx, nx) eigenvectors (columns)
    Vinv: np.ndarray       # (3, nx, nx) their inverse
    xc: np.ndarray         # (3, nx) particular solution x_p = xc + xv·s + Re(x̂ e^{iωt}) ...
    xv: np.ndarray         # (3, nx) ... xv ≠ 0 only for a free flight without restoring force
                           #     (free shafts in the dead zone): the secular drift, s from the piece start
    xh_re: np.ndarray      # (3, nx) ... x̂ = xh_re + i xh_im
    xh_im: np.ndarray
    xp: np.ndarray         # (3, N+1, nx) x_p at the sample instants
    e: np.ndarray          # (N+1,) e(t) at the sample instants
    edot: np.ndarray       # (N+1,) ė(t)
    dc: np.ndarray         # (3,) cd·xc
    dv: np.ndarray         # (3,) cd·xv
    vc: np.ndarray         # (3,) cv·xc
    vv: np.ndarray         # (3,) cv·xv
    dh_re: np.ndarray      # (3,) cd·x̂ (real, imaginary part)
    dh_im: np.ndarray
    vh_re: np.ndarray      # (3,) cv·x̂
    vh_im: np.ndarray
    cdV: np.ndarray        # (3, nx) cd·V (complex)
    cvV: np.ndarray        # (3, nx) cv·V
    n_modes: np.ndarray    # (3,) representative modes: one per real eigenvalue or conjugate pair
    mode: np.ndarray       # (3, nx) their eigenvalue indices
    weight: np.ndarray     # (3, nx) 1 (real) or 2 (pair: Re of one member, doubled)


class Flow(NamedTuple):
    """Result of propagate / monodromy / benettin (the state itself is advanced in place)."""

    region: int            # contact state at the end
    status: int            # OK, DIVERGED or TOO_MANY_SWITCHES
    poincare: np.ndarray   # (periods, nx) state at every mesh-period end
    jacobian: np.ndarray   # (nx, nx) d x_end / d x_start (monodromy); Q of the QR (benettin)
    cum_log: np.ndarray    # (periods, nx) running Σ log R_ii at every period end (benettin)


class Window(NamedTuple):
    """Result of record_window over a steady window of whole mesh periods."""

    region: int
    status: int
    samples: np.ndarray    # (periods·N, nx) state at every step start t = (n0 + i)·h
    poincare: np.ndarray   # (periods, nx) state at every mesh-period end
    onsets_drive: int      # entries into drive-flank contact
    onsets_back: int       # entries into back-flank contact
    dte_min_m: float       # exact extremes of δ over the window
    dte_max_m: float
    visited: np.ndarray    # (3,) bool: BACK, FREE, DRIVE visited


def samples_per_period_for(pair, requested: int) -> int:
    """Samples per mesh period: as requested, but ≥ 16 per period of the fastest mode.

    The grazing screen in the loop assumes a step that is short against every natural
    period (at most one extremum of δ per step), not only against the mesh period.
    """
    f_fast = float(model.natural_frequencies_hz(pair).max())
    return int(max(requested, math.ceil(16.0 * f_fast / pair.mesh_hz)))


def build_tables(pair, samples_per_period: int) -> Tables:
    N = samples_per_period
    h = pair.mesh_period_s / N
    w = pair.omega_rad_s
    cd, cv = model.contact_vector(pair), model.rate_vector(pair)
    A, g, gh = model.region_systems(pair)
    try:
        lam, V, Vinv, zeros, n_modes, mode, weight = modal_forms(A)
    except ArithmeticError as exc:
        if "repeated zero" not in str(exc):
            raise
        raise ValueError("free shafts with an undamped free flight (a repeated zero eigenvalue) are not "
                         "supported: set cm > 0 with mesh_damping 'always', or ct1 > 0 and ct2 > 0") from None
    Phi, xc, xv, xh, xp, e, edot, dc, dv, vc, vv, dh, vh, cdV, cvV = _tables_core(
        A, g, gh, lam, V, Vinv, zeros, w, h, N, pair.em, pair.er, pair.phi, cd, cv)
    stage_of_step, switch_k, switch_s = np.zeros(N, dtype=np.int64), -1, 0.0
    if len(model.stiffness_factors(pair)) > 1:
        u = model.stage_switch_fraction(pair) * N  # the change in steps from the period start
        k_sw = int(math.floor(u))
        stage_of_step[k_sw + (0 if u == k_sw else 1):] = 1
        if u != k_sw:
            switch_k, switch_s = k_sw, (u - k_sw) * h
    return Tables(
        N=N, h=h, omega=w, em=pair.em, er=pair.er, phi=pair.phi, b=pair.backlash_m,
        contact_damping=int(pair.mesh_damping == "contact"), cd=cd, cv=cv,
        stage_of_step=stage_of_step, switch_k=switch_k, switch_s=switch_s,
        A=A, g=g, gh_re=gh.real.copy(), gh_im=gh.imag.copy(), Phi=Phi, lam=lam, V=V,
        Vinv=Vinv, xc=xc, xv=xv, xh_re=xh.real.copy(), xh_im=xh.imag.copy(), xp=xp, e=e, edot=edot,
        dc=dc, dv=dv, vc=vc, vv=vv, dh_re=dh.real.copy(), dh_im=dh.imag.copy(),
        vh_re=vh.real.copy(), vh_im=vh.imag.copy(), cdV=cdV, cvV=cvV,
        n_modes=n_modes, mode=mode, weight=weight)


@njit(cache=True)
def _projections(xc, xv, xh, V, cd, cv):
    """δ and δ̇ rows of the particular solutions and of the modes: cd·xc, cd·xv, cv·xc, cv·xv,
    cd·x̂, cv·x̂, cd·V, cv·V (per system)."""
    R, n = xc.shape
    dc, dv, vc, vv = np.zeros(R), np.zeros(R), np.zeros(R), np.zeros(R)
    dh, vh = np.zeros(R, dtype=np.complex128), np.zeros(R, dtype=np.complex128)
    cdV, cvV = np.zeros((R, n), dtype=np.complex128), np.zeros((R, n), dtype=np.complex128)
    for r in range(R):
        for i in range(n):
            dc[r] += cd[i] * xc[r, i]
            dv[r] += cd[i] * xv[r, i]
            vc[r] += cv[i] * xc[r, i]
            vv[r] += cv[i] * xv[r, i]
            dh[r] += cd[i] * xh[r, i]
            vh[r] += cv[i] * xh[r, i]
            for j in range(n):
                cdV[r, j] += cd[i] * V[r, i, j]
                cvV[r, j] += cv[i] * V[r, i, j]
    return dc, dv, vc, vv, dh, vh, cdV, cvV


@njit(cache=True)
def _expm_balanced(A, balance):
    """exp(A) of a small matrix: balanced by the diagonal similarity `balance` (angles and rates
    differ in scale by ~ω), Taylor series of degree 16 on B/2^s with ‖B/2^s‖₁ ≤ 1/2 (truncation
    < 1e-18 relative), then s squarings.  As accurate as scipy's expm (checked against 40-digit
    arithmetic) at a fraction of its cost at this size."""
    n = A.shape[0]
    B = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            B[i, j] = A[i, j] * balance[j] / balance[i]
    norm = 0.0
    for j in range(n):
        col = 0.0
        for i in range(n):
            col += abs(B[i, j])
        norm = max(norm, col)
    s = max(0, int(math.ceil(math.log2(norm))) + 1) if norm > 0.5 else 0
    B /= 2.0**s
    term = np.eye(n)
    result = np.eye(n)
    tmp = np.empty((n, n))
    for j in range(1, 17):
        for a in range(n):
            for c in range(n):
                acc = 0.0
                for q in range(n):
                    acc += term[a, q] * B[q, c]
                tmp[a, c] = acc / j
        for a in range(n):
            for c in range(n):
                term[a, c] = tmp[a, c]
                result[a, c] += tmp[a, c]
    for _ in range(s):
        _matmul_into(result.copy(), result, tmp)  # result ← result²
    for i in range(n):
        for j in range(n):
            result[i, j] *= balance[i] / balance[j]
    return result


@functools.lru_cache(maxsize=256)  # a grid or sweep shares A across backlash and speed values
def _modal_forms_cached(shape, A_bytes):
    return _modal_forms(np.frombuffer(A_bytes).reshape(shape))


def modal_forms(A):
    """(lam, V, Vinv, zero, n_modes, mode, weight) of every system matrix A[r] (see Tables;
    zero[r]: index of the zero eigenvalue of a free flight, −1 if none).  Depends on A alone
    (not on backlash, speed or the forcing), so it is computed once per distinct A; the
    arrays are shared and must not be modified."""
    return _modal_forms_cached(A.shape, np.ascontiguousarray(A, dtype=float).tobytes())


@njit(cache=True)
def _modal_forms(A):
    R, n = A.shape[0], A.shape[1]
    lam = np.empty((R, n), dtype=np.complex128)
    V = np.empty((R, n, n), dtype=np.complex128)
    Vinv = np.empty((R, n, n), dtype=np.complex128)
    zeros = np.full(R, -1, dtype=np.int64)
    n_modes = np.zeros(R, dtype=np.int64)
    mode = np.zeros((R, n), dtype=np.int64)
    weight = np.zeros((R, n))
    for r in range(R):
        w, v = np.linalg.eig(A[r].astype(np.complex128))
        for j in range(n):
            if abs(w[j].imag) <= 1e-12 * abs(w[j]):
                w[j] = w[j].real
        V[r] = v
        Vinv[r] = np.linalg.inv(v)
        scale = 0.0
        for j in range(n):
            scale = max(scale, abs(w[j]))
        for j in range(n):
            if abs(w[j]) <= 1e-10 * scale:
                if zeros[r] >= 0:
                    raise ArithmeticError("repeated zero eigenvalue: no modal form")
                zeros[r] = j
                w[j] = 0.0
        lam[r] = w
        # one representative per real eigenvalue (weight 1) or conjugate pair (weight 2)
        m = 0
        for j in range(n):
            if w[j].imag == 0.0:
                mode[r, m], weight[r, m] = j, 1.0
                m += 1
            elif w[j].imag > 0.0:
                best = -1
                for q in range(n):
                    if q != j and abs(w[q] - np.conj(w[j])) <= 1e-9 * abs(w[j]):
                        best = q
                if best < 0:
                    raise ArithmeticError("eigenvalues of a real system matrix are not in conjugate pairs")
                mode[r, m], weight[r, m] = j, 2.0
                m += 1
        n_modes[r] = m
    return lam, V, Vinv, zeros, n_modes, mode, weight


@njit(cache=True)
def _tables_core(A, g, gh, lam, V, Vinv, zeros, omega, h, N, em, er, phi, cd, cv):
    """exp(A h), particular solutions, sample tables and δ, δ̇ projections of every linear
    system (compiled: this setup would otherwise cost more than a case's propagation)."""
    R, n = A.shape[0], A.shape[1]
    # similarity that balances angles against rates (rates scaled by the fastest frequency)
    nq = n // 2
    w_ref = 1.0
    for r in range(R):
        for i in range(n - nq, n):
            w_ref = max(w_ref, abs(A[r, i, 0]))
    balance = np.ones(n)
    balance[n - nq:] = math.sqrt(w_ref)
    Phi = np.empty((R, n, n))
    xc = np.zeros((R, n))
    xv = np.zeros((R, n))
    xh = np.empty((R, n), dtype=np.complex128)
    xp = np.empty((R, N + 1, n))
    for r in range(R):
        Phi[r] = _expm_balanced(A[r] * h, balance)
        zero = zeros[r]
        if zero < 0:
            xc[r] = -np.linalg.solve(A[r], g[r])
        else:
            # constant forcing along the null direction drives a drift x_c + xv·s:
            # xv = w₀ (u₀·g), x_c = −Σ_{j≠0} V_j (Vinv_j·g) / λ_j
            for j in range(n):
                coef = 0j
                for i in range(n):
                    coef += Vinv[r, j, i] * g[r, i]
                for i in range(n):
                    if j == zero:
                        xv[r, i] += (V[r, i, j] * coef).real
                    else:
                        xc[r, i] -= (V[r, i, j] * coef / lam[r, j]).real
        xh[r] = np.linalg.solve(1j * omega * np.eye(n) - A[r].astype(np.complex128), gh[r])
        for k in range(N + 1):
            ph = 2.0 * math.pi * k / N
            c, sn = math.cos(ph), math.sin(ph)
            for i in range(n):
                xp[r, k, i] = xc[r, i] + xh[r, i].real * c - xh[r, i].imag * sn
    e = np.empty(N + 1)
    edot = np.empty(N + 1)
    for k in range(N + 1):
        ph = 2.0 * math.pi * k / N + phi
        e[k] = em + er * math.sin(ph)
        edot[k] = er * omega * math.cos(ph)
    dc, dv, vc, vv, dh, vh, cdV, cvV = _projections(xc, xv, xh, V, cd, cv)
    return Phi, xc, xv, xh, xp, e, edot, dc, dv, vc, vv, dh, vh, cdV, cvV


# ---------------------------------------------------------------- Python API

_NO_SAMPLES = np.zeros((0, 0))
_NO_TANGENT = np.zeros((0, 0))


def _call(tab, x, n0, region, periods, Y, log_r, qr_every, record):
    nx = len(x)
    poincare = np.zeros((periods, nx))
    cum_log = np.zeros((periods, nx))
    samples = np.zeros((periods * tab.N, nx)) if record else np.zeros((0, nx))
    stats = np.array([0.0, 0.0, np.inf, -np.inf, 0.0, 0.0, 0.0])
    region, status = _run(tab, x, n0, region, periods * tab.N, Y, log_r, qr_every, record, samples,
                          poincare, cum_log, stats)
    return region, status, poincare, cum_log, samples, stats


def propagate(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int) -> Flow:
    """Advance x (in place) by whole mesh periods from global step n0 (t = n0·h)."""
    region, status, poincare, _, _, _ = _call(tab, x, n0, region, periods, _NO_TANGENT, np.zeros(len(x)), 0, False)
    return Flow(region, status, poincare, _NO_TANGENT, _NO_SAMPLES)


def monodromy(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int) -> Flow:
    """Advance x (in place) and return the Jacobian of the flow over `periods` mesh periods
    (the monodromy matrix of a periodic orbit through x; saltation included)."""
    M = np.eye(len(x))
    region, status, poincare, _, _, _ = _call(tab, x, n0, region, periods, M, np.zeros(len(x)), 0, False)
    return Flow(region, status, poincare, M, _NO_SAMPLES)


def benettin(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int, Y: np.ndarray,
             log_r: np.ndarray, qr_every: int) -> Flow:
    """Advance x and the tangent basis Y (both in place), re-orthonormalising Y every
    qr_every steps and at each period end; log R_ii accumulate in log_r (in place)."""
    region, status, poincare, cum_log, _, _ = _call(tab, x, n0, region, periods, Y, log_r, qr_every, False)
    return Flow(region, status, poincare, Y, cum_log)


def record_window(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int) -> Window:
    """Advance x (in place) over a window, recording samples, exact extremes and contacts."""
    region, status, poincare, _, samples, stats = _call(
        tab, x, n0, region, periods, _NO_TANGENT, np.zeros(len(x)), 0, True)
    return Window(region, status, samples, poincare, int(stats[0]), int(stats[1]), float(stats[2]),
                  float(stats[3]), stats[4:7] > 0)


def shoot(tab: Tables, x_guess: np.ndarray, k: int, scale: np.ndarray, tol_stop: float, tol_accept: float,
          max_iter: int):
    """Newton on P^k(x) = x on the section t ≡ 0 (mod T), from x_guess: (x*, monodromy at x*,
    its eigenvalues) or None.  Stops at |P^k(x) − x|·scale ≤ tol_stop, or when rounding stalls it below tol_accept."""
    x = np.ascontiguousarray(x_guess, dtype=float).copy()
    M = np.eye(len(x))
    mu = np.zeros(len(x), dtype=np.complex128)
    ok = _shoot(tab, x, k, scale, tol_stop, tol_accept, max_iter, M, mu)
    return (x, M, mu) if ok else None


@njit(cache=True)
def _shoot(tab, x, k, scale, tol_stop, tol_accept, max_iter, M, mu):
    nx = x.shape[0]
    x_end = np.empty(nx)
    no = np.zeros((0, nx))
    poincare = np.zeros((k, nx))
    cum = np.zeros((k, nx))
    log_r = np.zeros(nx)
    stats = np.zeros(7)
    last = np.inf
    for _ in range(max_iter):
        for a in range(nx):
            x_end[a] = x[a]
        M[:, :] = np.eye(nx)
        d0 = -tab.e[0]
        for a in range(nx):
            d0 += tab.cd[a] * x[a]
        _, status = _run(tab, x_end, 0, _region(d0, tab.b), k * tab.N, M, log_r, 0, False, no, poincare, cum, stats)
        if status != OK:
            return False
        res = 0.0
        for a in range(nx):
            res = max(res, abs((x_end[a] - x[a]) * scale[a]))
        if res <= tol_stop or (res <= tol_accept and res >= 0.5 * last):
            mu[:] = np.linalg.eigvals(M.astype(np.complex128))
            return True
        J = M - np.eye(nx)
        dx = np.linalg.solve(J, x - x_end)
        for a in range(nx):
            if not math.isfinite(dx[a]):
                return False
            x[a] += dx[a]
        last = res
    return False


# ---------------------------------------------------------------- compiled loop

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
    nx = x.shape[0]
    c, s = math.cos(phase), math.sin(phase)
    y = np.empty(nx)
    for i in range(nx):
        y[i] = x[i] - (tab.xc[r, i] + tab.xh_re[r, i] * c - tab.xh_im[r, i] * s)
    for m in range(tab.n_modes[r]):
        j = tab.mode[r, m]
        acc = 0j
        for i in range(nx):
            acc += tab.Vinv[r, j, i] * y[i]
        z[m] = acc


@njit(cache=True)
def _delta_at(tab, r, z, phase0, s):
    """(δ, δ̇) at offset s from a start with modal coefficients z and phase0."""
    ph = phase0 + tab.omega * s
    c, sn = math.cos(ph), math.sin(ph)
    d = tab.dc[r] + tab.dv[r] * s + tab.dh_re[r] * c - tab.dh_im[r] * sn - tab.em - tab.er * math.sin(ph + tab.phi)
    v = tab.vc[r] + tab.vv[r] * s + tab.vh_re[r] * c - tab.vh_im[r] * sn - tab.er * tab.omega * math.cos(ph + tab.phi)
    for m in range(tab.n_modes[r]):
        j = tab.mode[r, m]
        ez = np.exp(tab.lam[r, j] * s) * z[m]
        d += tab.weight[r, m] * (tab.cdV[r, j] * ez).real
        v += tab.weight[r, m] * (tab.cvV[r, j] * ez).real
    return d, v


@njit(cache=True)
def _propagate_modal(tab, r, z, phase0, s, out, E, tangent):
    """out ← x(s) in region r; with tangent also E ← exp(A_r s) (same exponentials)."""
    nx = out.shape[0]
    ph = phase0 + tab.omega * s
    c, sn = math.cos(ph), math.sin(ph)
    for i in range(nx):
        out[i] = tab.xc[r, i] + tab.xv[r, i] * s + tab.xh_re[r, i] * c - tab.xh_im[r, i] * sn
    if tangent:
        E[:, :] = 0.0
    for m in range(tab.n_modes[r]):
        j = tab.mode[r, m]
        w = tab.weight[r, m]
        e = np.exp(tab.lam[r, j] * s)
        ez = e * z[m]
        for i in range(nx):
            out[i] += w * (tab.V[r, i, j] * ez).real
        if tangent:
            for i in range(nx):
                vi = w * tab.V[r, i, j] * e
                for k in range(nx):
                    E[i, k] += (vi * tab.Vinv[r, j, k]).real


@njit(cache=True)
def _root(tab, r, z, phase0, thr, a, fa, c, fc):
    """Root of δ(s) − thr in [a, c], sign(fa) ≠ sign(fc): Newton on the exact δ, δ̇ from the
    secant guess, falling back to bisection whenever a step leaves the bracket."""
    ftol = 1e-15 * (tab.er + tab.b + abs(tab.em))
    s = (a * fc - c * fa) / (fc - fa)
    if not (a < s < c):
        s = 0.5 * (a + c)
    for _ in range(80):
        fs, vs = _delta_at(tab, r, z, phase0, s)
        fs -= thr
        if abs(fs) <= ftol:
            return s
        if (fs > 0) == (fa > 0):
            a, fa = s, fs
        else:
            c, fc = s, fs
        if c - a < 1e-14 * tab.h:
            break
        s_new = s - fs / vs if vs != 0.0 else 0.5 * (a + c)
        s = s_new if a < s_new < c else 0.5 * (a + c)
    return c


@njit(cache=True)
def _rate_root(tab, r, z, phase0, a, va, c):
    """Zero of δ̇ in [a, c] (sign change given, va = δ̇(a)) by bisection on the exact modal form."""
    while c - a > 1e-14 * tab.h:
        m = 0.5 * (a + c)
        if (_delta_at(tab, r, z, phase0, m)[1] > 0) == (va > 0):
            a = m
        else:
            c = m
    return 0.5 * (a + c)


@njit(cache=True, inline="always")
def _hermite_min(g0, gv0, g1, gv1):
    """Minimum over the step of the cubic Hermite interpolant of g (gv = dg/du, u in [0, 1])."""
    worst = min(g0, g1)
    if gv0 < 0.0 and gv1 > 0.0:
        for m in range(1, 16):
            u = m / 16.0
            gu = ((2 * u**3 - 3 * u**2 + 1) * g0 + (u**3 - 2 * u**2 + u) * gv0
                  + (-2 * u**3 + 3 * u**2) * g1 + (u**3 - u**2) * gv1)
            worst = min(worst, gu)
    return worst


@njit(cache=True, inline="always")
def _thresholds(r, b, k):
    """k-th surface bounding region r: (thr, sign, entered region); inside is sign·(δ − thr) > 0.
    Returns sign = 0 when region r has fewer surfaces."""
    if r == DRIVE:
        return (b, 1.0, FREE if b > 0.0 else BACK) if k == 0 else (0.0, 0.0, r)
    if r == BACK:
        return (-b, -1.0, FREE if b > 0.0 else DRIVE) if k == 0 else (0.0, 0.0, r)
    return (b, -1.0, DRIVE) if k == 0 else (-b, 1.0, BACK)


@njit(cache=True)
def _graze_suspect(r, b, d0, v0, d1, v1, h):
    """Could δ touch a surface of region r inside a step that starts and ends in region r?
    The cubic Hermite bound is within O(h⁴) of the exact minimum; the margin covers that."""
    margin = 0.05 * h * (abs(v0) + abs(v1))
    for k in range(2):
        thr, sign, _ = _thresholds(r, b, k)
        if sign == 0.0:
            break
        if _hermite_min(sign * (d0 - thr), sign * v0 * h, sign * (d1 - thr), sign * v1 * h) < margin:
            return True
    return False


@njit(cache=True)
def _first_crossing(tab, si, r, z, phase0, length, d0, v0, on_surface):
    """Earliest s in [0, length] where δ leaves region r (linear system si): (s, entered
    region, surface δ value), or (-1, r, 0).

    on_surface: the piece starts on the surface just crossed (+1: δ = +b, -1: δ = −b, 0: no).
    There g(0) = 0 exactly, whatever rounding says, so that crossing is never found again
    (likewise a start within rounding of a surface).  With at most one extremum of δ per
    step, δ leaves through a surface either by ending outside it (one root) or by an
    interior extremum beyond it (a root before the extremum); a piece that starts on the
    surface and ends outside returns after its extremum.  Extrema are located exactly (zero
    of δ̇), so a dip of any depth is found at any step size.
    """
    best_s, best_r, best_thr = -1.0, r, 0.0
    if length <= 1e-13 * tab.h:
        return best_s, best_r, best_thr
    gtol = 1e-12 * (tab.er + tab.b + abs(tab.em))
    d1, v1 = _delta_at(tab, si, z, phase0, length)
    for k in range(2):
        thr, sign, nr = _thresholds(r, tab.b, k)
        if sign == 0.0:
            break
        g0 = sign * (d0 - thr)
        on = (on_surface != 0 and thr == on_surface * tab.b) or abs(g0) <= gtol
        if on:
            g0 = 0.0
        gv0, g1, gv1 = sign * v0, sign * (d1 - thr), sign * v1
        inside = sign * 1e-300  # f = δ − thr just inside the region
        s_hit = -1.0
        if g0 < 0.0:
            s_hit = 0.0  # starts outside: only a zero-width dead zone (b = 0) gets here
        elif g1 < 0.0:
            if not on:
                s_hit = _root(tab, si, z, phase0, thr, 0.0, d0 - thr, length, d1 - thr)
            elif gv0 <= 0.0:
                s_hit = 0.0  # on the surface, moving out: leaves at once
            elif gv1 < 0.0:  # in and out again: the way out lies beyond the extremum
                se = _rate_root(tab, si, z, phase0, 0.0, v0, length)
                fe = _delta_at(tab, si, z, phase0, se)[0] - thr
                s_hit = _root(tab, si, z, phase0, thr, se, fe, length, d1 - thr) if sign * fe > 0.0 else se
            else:
                s_hit = _root(tab, si, z, phase0, thr, 0.0, inside, length, d1 - thr)
        elif gv0 < 0.0 < gv1 and not on:  # a dip inside the step: is its bottom outside?
            se = _rate_root(tab, si, z, phase0, 0.0, v0, length)
            fe = _delta_at(tab, si, z, phase0, se)[0] - thr
            if sign * fe < 0.0:
                s_hit = _root(tab, si, z, phase0, thr, 0.0, d0 - thr, se, fe)
        if s_hit >= 0.0 and (best_s < 0.0 or s_hit < best_s):
            best_s, best_r, best_thr = s_hit, nr, thr
    return best_s, best_r, best_thr


@njit(cache=True)
def _extremum(tab, r, z, phase0, length, v_start, stats):
    """Widen [stats[2], stats[3]] = [δmin, δmax] by δ at the zero of δ̇ in (0, length)."""
    d = _delta_at(tab, r, z, phase0, _rate_root(tab, r, z, phase0, 0.0, v_start, length))[0]
    stats[2] = min(stats[2], d)
    stats[3] = max(stats[3], d)


@njit(cache=True, inline="always")
def _matmul_into(A, Y, tmp):
    """Y ← A Y (explicit loops: BLAS call overhead dominates at this size)."""
    n = Y.shape[0]
    for i in range(n):
        for k in range(n):
            acc = 0.0
            for j in range(n):
                acc += A[i, j] * Y[j, k]
            tmp[i, k] = acc
    for i in range(n):
        for k in range(n):
            Y[i, k] = tmp[i, k]


@njit(cache=True)
def _rhs_region(tab, r, x, phase, out):
    nx = x.shape[0]
    c, s = math.cos(phase), math.sin(phase)
    for i in range(nx):
        acc = tab.g[r, i] + tab.gh_re[r, i] * c - tab.gh_im[r, i] * s
        for j in range(nx):
            acc += tab.A[r, i, j] * x[j]
        out[i] = acc


@njit(cache=True)
def _saltation(tab, r_old, r_new, x, phase, v, Y):
    """Y ← S Y at a crossing where the vector field jumps (contact-only mesh damping):
    S = I + (f_new − f_old) ∇δᵀ / δ̇."""
    nx = x.shape[0]
    f_old = np.empty(nx)
    f_new = np.empty(nx)
    _rhs_region(tab, r_old, x, phase, f_old)
    _rhs_region(tab, r_new, x, phase, f_new)
    Yn = Y.copy()
    for k in range(nx):
        acc = 0.0
        for j in range(nx):
            acc += tab.cd[j] * Y[j, k]
        for i in range(nx):
            Yn[i, k] = Y[i, k] + (f_new[i] - f_old[i]) * acc / v
    Y[:, :] = Yn


@njit(cache=True)
def _run(tab, x, n0, region, nsteps, Y, log_r, qr_every, record, samples, poincare, cum_log, stats):
    """Advance nsteps sample steps from global step n0 (t = n0·h); see the Python API above.

    x, Y, log_r are updated in place; Y of shape (0, 0) skips the tangent dynamics, and
    qr_every = 0 propagates Y without re-orthonormalisation.  stats accumulates
    [drive onsets, back onsets, δmin, δmax, visited BACK, FREE, DRIVE] when record is set.
    Returns (region, status).
    """
    N = tab.N
    h = tab.h
    nx = x.shape[0]
    tangent = Y.shape[0] == nx
    xn = np.empty(nx)
    xs = np.empty(nx)
    x_start = np.empty(nx)
    E = np.empty((nx, nx))
    Ytmp = np.empty((nx, nx))
    z = np.empty(nx, dtype=np.complex128)
    jp = 0
    for i in range(nsteps):
        n = n0 + i
        k = n % N
        phase0 = 2.0 * math.pi * k / N
        r = region
        stage = tab.stage_of_step[k]
        si = 3 * stage + r
        for a in range(nx):
            x_start[a] = x[a]
        # fast path: the whole step inside one linear system
        for a in range(nx):
            acc = tab.xp[si, k + 1, a] + tab.xv[si, a] * h
            for bb in range(nx):
                acc += tab.Phi[si, a, bb] * (x[bb] - tab.xp[si, k, bb])
            xn[a] = acc
        d0, v0, d1, v1 = -tab.e[k], -tab.edot[k], -tab.e[k + 1], -tab.edot[k + 1]
        for a in range(nx):
            d0 += tab.cd[a] * x[a]
            v0 += tab.cv[a] * x[a]
            d1 += tab.cd[a] * xn[a]
            v1 += tab.cv[a] * xn[a]
        suspect = k == tab.switch_k or _region(d1, tab.b) != r or _graze_suspect(r, tab.b, d0, v0, d1, v1, h)
        if not suspect:
            for a in range(nx):
                x[a] = xn[a]
            if tangent:
                _matmul_into(tab.Phi[si], Y, Ytmp)
        else:
            s = 0.0
            for a in range(nx):
                xs[a] = x[a]
            dd, vv = d0, v0
            on_surface = 0
            crossings = 0
            while True:
                end = tab.switch_s if (k == tab.switch_k and stage == 0) else h
                ph = phase0 + tab.omega * s
                _modal_coeffs(tab, si, xs, ph, z)
                sc, nr, thr = _first_crossing(tab, si, r, z, ph, end - s, dd, vv, on_surface)
                if record:  # an extremum inside this piece of the step
                    piece = end - s if sc < 0.0 else sc
                    if piece > 0.0 and vv * _delta_at(tab, si, z, ph, piece)[1] < 0.0:
                        _extremum(tab, si, z, ph, piece, vv, stats)
                if sc < 0.0:
                    _propagate_modal(tab, si, z, ph, end - s, xs, E, tangent)
                    if tangent:
                        _matmul_into(E, Y, Ytmp)
                    if end == h:
                        break
                    # the stiffness changes at a fixed instant: the state is continuous, no saltation
                    s = end
                    stage = 1
                    si = 3 + r
                    ph = phase0 + tab.omega * s
                    dd = -tab.em - tab.er * math.sin(ph + tab.phi)
                    vv = -tab.er * tab.omega * math.cos(ph + tab.phi)
                    for a in range(nx):
                        dd += tab.cd[a] * xs[a]
                        vv += tab.cv[a] * xs[a]
                    on_surface = 0
                    continue
                _propagate_modal(tab, si, z, ph, sc, xs, E, tangent)
                if tangent:
                    _matmul_into(E, Y, Ytmp)
                s += sc
                ph = phase0 + tab.omega * s
                on_surface = 1 if thr > 0.0 or (thr == 0.0 and nr == DRIVE) else -1
                dd = thr  # on the surface by construction
                vv = -tab.er * tab.omega * math.cos(ph + tab.phi)
                for a in range(nx):
                    vv += tab.cv[a] * xs[a]
                if tangent and tab.contact_damping and vv != 0.0:
                    _saltation(tab, si, 3 * stage + nr, xs, ph, vv, Y)
                if record:
                    if nr == DRIVE:
                        stats[0] += 1.0
                    elif nr == BACK:
                        stats[1] += 1.0
                    stats[4 + nr] = 1.0
                r = nr
                si = 3 * stage + r
                crossings += 1
                if crossings > MAX_CROSSINGS_PER_STEP:
                    return region, TOO_MANY_SWITCHES
            for a in range(nx):
                x[a] = xs[a]
            region = r
            d1, v1 = -tab.e[k + 1], -tab.edot[k + 1]
            for a in range(nx):
                d1 += tab.cd[a] * x[a]
                v1 += tab.cv[a] * x[a]
        if not (abs(d1) < BLOWUP_M and math.isfinite(v1)):
            return region, DIVERGED
        if record:
            for a in range(nx):
                samples[i, a] = x_start[a]
            stats[4 + region] = 1.0
            stats[2] = min(stats[2], d1)
            stats[3] = max(stats[3], d1)
            # exact interior extremum: δ̇ changes sign within a single-system step
            if v0 * v1 < 0.0 and not suspect:
                _modal_coeffs(tab, si, x_start, phase0, z)
                _extremum(tab, si, z, phase0, h, v0, stats)
        if tangent and qr_every > 0 and ((n + 1) % qr_every == 0 or (k + 1) == N):
            qr_reorthonormalize(Y, log_r)
        if k + 1 == N:
            if jp < poincare.shape[0]:
                for a in range(nx):
                    poincare[jp, a] = x[a]
                    cum_log[jp, a] = log_r[a]
            jp += 1
    return region, OK

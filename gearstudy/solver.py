"""Steady-state simulation of one case: transient, steady window, regime, Lyapunov, Floquet.

``simulate(pair)`` starts from rest at the static equilibrium of the mean load, runs the
exact piecewise propagator (``gearstudy.kernel``) until the stroboscopic (Poincaré) points
repeat with some period k ≤ 16 to ``rtol``, then records a steady window.  A response
that does not settle is classified only when its Lyapunov exponent says why
(chaotic: LLE > 0; quasi-periodic: LLE ≈ 0); otherwise it is reported ``not converged``.
"""
from __future__ import annotations

import dataclasses
import math
from collections import namedtuple

import numpy as np
import scipy.linalg

from . import model
from .params import GearPair
from .kernel import run
from .lyapunov import fit_exponents

MAX_PERIOD = 16
STATUS = ("ok", "not converged", "failed")
REGIMES = ("no-contact", "no-impact", "single-sided", "double-sided")

Tables = namedtuple("Tables", [
    "N", "h", "omega", "em", "er", "phi", "b", "rb1", "rb2", "km", "cm", "contact_damping",
    "A", "g", "gh_re", "gh_im", "Phi", "lam", "V", "Vinv", "xc", "xh_re", "xh_im", "xp",
    "e", "edot", "dc", "dh_re", "dh_im", "vh_re", "vh_im", "cdV", "cvV", "n_modes", "mode", "weight"])


def _modes(lam: np.ndarray):
    """Representative eigenvalue indices (real: weight 1; conjugate pair: the +imag one, weight 2)."""
    idx, w = [], []
    for j, value in enumerate(lam):
        if abs(value.imag) <= 1e-12 * abs(value):
            idx.append(j)
            w.append(1.0)
        elif value.imag > 0:
            partner = int(np.argmin(np.abs(lam - value.conjugate())))
            if partner == j or abs(lam[partner] - value.conjugate()) > 1e-9 * abs(value):
                raise ArithmeticError("eigenvalues of a real system matrix are not in conjugate pairs")
            idx.append(j)
            w.append(2.0)
    return idx + [0] * (4 - len(idx)), w + [0.0] * (4 - len(w)), len(idx)


def samples_per_period_for(pair: GearPair, requested: int) -> int:
    """Samples per mesh period: as requested, but ≥ 16 per period of the fastest mode.

    The grazing screen and the cubic bounds in the kernel assume a step that is short
    against every natural period, not only against the mesh period.
    """
    f_fast = float(model.natural_frequencies_hz(pair).max())
    return int(max(requested, math.ceil(16.0 * f_fast / pair.mesh_hz)))


def build_tables(pair: GearPair, samples_per_period: int) -> Tables:
    N = samples_per_period
    h = pair.mesh_period_s / N
    w = pair.omega_rad_s
    cd = model.contact_vector(pair)
    cv = np.roll(cd, 2)
    phases = 2 * np.pi * np.arange(N + 1) / N
    parts = {k: [] for k in ("A", "g", "gh", "Phi", "lam", "V", "Vinv", "xc", "xh", "xp", "mode", "weight", "n")}
    for r in model.REGIONS:
        A, g, gh = model.region_system(pair, r)
        xc, xh = model.particular_solution(A, g, gh, w)
        lam, V = np.linalg.eig(A)
        lam = np.where(np.abs(lam.imag) <= 1e-12 * np.abs(lam), lam.real, lam)
        parts["A"].append(A)
        parts["g"].append(g)
        parts["gh"].append(gh)
        parts["Phi"].append(scipy.linalg.expm(A * h))
        parts["lam"].append(lam.astype(complex))
        mode, weight, count = _modes(lam.astype(complex))
        parts["mode"].append(mode)
        parts["weight"].append(weight)
        parts["n"].append(count)
        parts["V"].append(V.astype(complex))
        parts["Vinv"].append(np.linalg.inv(V).astype(complex))
        parts["xc"].append(xc)
        parts["xh"].append(xh)
        parts["xp"].append(xc + np.real(np.exp(1j * phases)[:, None] * xh[None, :]))
    P = {k: np.ascontiguousarray(np.array(v)) for k, v in parts.items()}
    e, edot = model.mesh_error(pair, phases / w)
    return Tables(
        N=N, h=h, omega=w, em=pair.em, er=pair.er, phi=pair.phi, b=pair.backlash_m,
        rb1=pair.rb1, rb2=pair.rb2, km=pair.km, cm=pair.cm,
        contact_damping=int(pair.mesh_damping == "contact"),
        A=P["A"], g=P["g"], gh_re=P["gh"].real.copy(), gh_im=P["gh"].imag.copy(),
        Phi=P["Phi"], lam=P["lam"], V=P["V"], Vinv=P["Vinv"], xc=P["xc"],
        xh_re=P["xh"].real.copy(), xh_im=P["xh"].imag.copy(), xp=P["xp"],
        e=np.ascontiguousarray(e), edot=np.ascontiguousarray(edot),
        dc=P["xc"] @ cd, dh_re=(P["xh"] @ cd).real.copy(), dh_im=(P["xh"] @ cd).imag.copy(),
        vh_re=(P["xh"] @ cv).real.copy(), vh_im=(P["xh"] @ cv).imag.copy(),
        cdV=np.ascontiguousarray(np.einsum("i,rij->rj", cd, P["V"])),
        cvV=np.ascontiguousarray(np.einsum("i,rij->rj", cv, P["V"])),
        n_modes=P["n"].astype(np.int64), mode=P["mode"].astype(np.int64), weight=P["weight"].astype(float))


@dataclasses.dataclass
class CaseResult:
    """Steady-state response of one case (SI units). Arrays cover the steady window."""

    status: str
    regime: str
    motion: str
    period: int | None
    mesh_hz: float
    samples_per_period: int
    transient_s: float
    dte_min_m: float
    dte_max_m: float
    dte_rms_m: float
    dte_amp_m: float
    force_rms_N: float
    force_max_N: float
    impacts_per_period: dict
    lle_per_s: float
    lle_error_per_s: float
    lyapunov_spectrum_per_s: np.ndarray
    floquet_multipliers: np.ndarray | None
    message: str
    t_s: np.ndarray
    theta1_rad: np.ndarray
    theta2_rad: np.ndarray
    dtheta1_rad_s: np.ndarray
    dtheta2_rad_s: np.ndarray
    dte_m: np.ndarray
    dte_rate_m_s: np.ndarray
    poincare: np.ndarray
    final_state: np.ndarray
    convergence_m: np.ndarray  # transient: max |P_j − P_{j−k}| per mesh period (metres)

    def summary(self) -> dict:
        """JSON-ready scalars (the `gearstudy case --json` object)."""
        fm = self.floquet_multipliers
        return {
            "status": self.status, "regime": self.regime, "motion": self.motion,
            "period": self.period, "mesh_hz": self.mesh_hz, "transient_s": self.transient_s,
            "dte_min": self.dte_min_m, "dte_max": self.dte_max_m, "dte_rms": self.dte_rms_m,
            "dte_amp": self.dte_amp_m, "force_rms": self.force_rms_N, "force_max": self.force_max_N,
            "impacts_per_period": self.impacts_per_period,
            "lle": self.lle_per_s, "lle_error": self.lle_error_per_s,
            "lyapunov_spectrum": [float(v) for v in self.lyapunov_spectrum_per_s],
            "floquet_multipliers": None if fm is None else [
                {"re": float(m.real), "im": float(m.imag), "abs": float(abs(m))} for m in fm],
            "samples_per_period": self.samples_per_period, "message": self.message,
        }


def detect_period(poincare: np.ndarray, scale: np.ndarray, tol: float) -> int | None:
    """Smallest k ≤ 16 with the last max(2k, 8) Poincaré points repeating after k to tol.

    A decaying transient mode near a multiple of the stroboscopic frequency (here the
    52 Hz mode against 625/12 Hz) makes P_j − P_{j−12} small long before the orbit has
    settled.  So k is refused while a smaller k' is still closing in (residual within
    1000·tol): the true minimal period keeps every smaller residual at orbit scale.
    """
    P = poincare * scale
    residual = []
    for k in range(1, MAX_PERIOD + 1):
        m = max(2 * k, 8)
        if len(P) < m + k:
            return None
        residual.append(np.max(np.abs(P[-m:] - P[-m - k:-k])))
        if residual[-1] < tol:
            return k if min(residual) >= residual[-1] and all(r > 1e3 * tol for r in residual[:-1]) else None
    return None


def classify_regime(visited: np.ndarray) -> str:
    back, free, drive = (bool(v) for v in visited)
    if back:
        return "double-sided"
    if free and drive:
        return "single-sided"
    return "no-contact" if free else "no-impact"


def simulate(pair: GearPair, *, samples_per_period: int = 32, rtol: float = 1e-8,
             max_transient_s: float = 30.0, window_periods: int = 64,
             lyapunov_window_s: float = 1.0, lyapunov_max_s: float = 32.0,
             lyapunov_rtol: float = 0.005, lyapunov: bool = True,
             x0: np.ndarray | None = None) -> CaseResult:
    """Steady-state response of one gear pair (see module docstring).

    rtol: Poincaré points must repeat to rtol·max(e_r, b) (state in metres on the line of action);
    window_periods: length of the recorded steady window (rounded up to whole orbit periods);
    lyapunov_window_s: first averaging window of the Lyapunov spectrum, doubled until the
        two halves agree to lyapunov_rtol·|LLE| or the window reaches lyapunov_max_s;
    lyapunov: False skips the tangent dynamics (no exponents, no Floquet multipliers, and a
        response that does not settle is then reported as not converged);
    x0: start state at t = 0 (continuation), default the static equilibrium.
    """
    for name, value, lo in (("samples_per_period", samples_per_period, 4), ("rtol", rtol, 0.0),
                            ("max_transient_s", max_transient_s, 0.0),
                            ("window_periods", window_periods, 1),
                            ("lyapunov_window_s", lyapunov_window_s, 0.0),
                            ("lyapunov_max_s", lyapunov_max_s, 0.0), ("lyapunov_rtol", lyapunov_rtol, 0.0)):
        if not (np.isfinite(value) and value > lo):
            raise ValueError(f"{name} = {value!r} is out of range: allowed > {lo}")
    N = samples_per_period_for(pair, samples_per_period)
    tab = build_tables(pair, N)
    T = pair.mesh_period_s
    x = (model.static_equilibrium(pair) if x0 is None else np.array(x0, dtype=float)).copy()
    if x.shape != (4,) or not np.all(np.isfinite(x)):
        raise ValueError("x0 must be 4 finite numbers [θ1, θ2, θ̇1, θ̇2]")
    cd = model.contact_vector(pair)
    region = model.region_of(cd @ x - pair.em - pair.er * math.sin(pair.phi), pair.backlash_m)
    Y = np.eye(4) if lyapunov else np.zeros((0, 0))
    log_r = np.zeros(4)
    rates = np.concatenate([np.abs(np.linalg.eigvals(tab.A[r]).real) for r in range(3)])
    # re-orthonormalise before the fastest contraction (~e^-4) can swamp the slow directions
    qr_every = max(1, int(4.0 / rates.max() / tab.h))
    scale = np.array([pair.rb1, pair.rb2, pair.rb1 / pair.omega_rad_s, pair.rb2 / pair.omega_rad_s])
    tol = rtol * max(pair.er, pair.backlash_m, 1e-6)
    stats = np.zeros(7)
    no_samples = np.zeros((0, 4))

    def advance(n0, region, periods, record, qr=qr_every, Ymat=Y, logs=log_r):
        P = np.zeros((periods, 4))
        L = np.zeros((periods, 4))
        S = np.zeros((periods * N, 4)) if record else no_samples
        region, code = run(tab, x, n0, region, periods * N, Ymat, logs, qr, record, S, P, L, stats)
        return region, code, P, L, S

    def failed(message, n):
        return _failed_result(pair, N, n * tab.h, message)

    chunk = max(32, int(0.1 * pair.mesh_hz))
    max_periods = int(math.ceil(max_transient_s / T))
    n = 0
    points = []
    period = None
    while n // N < max_periods:
        region, code, P, _, _ = advance(n, region, chunk, False)
        n += chunk * N
        if code:
            return failed(_code_message(code), n)
        points.append(P)
        recent = np.concatenate(points[-3:])
        period = detect_period(recent, scale, tol)
        if period:
            break
    transient_s = n * tab.h
    history = np.concatenate(points) * scale
    k = period or 1
    convergence = np.max(np.abs(history[k:] - history[:-k]), axis=1) if len(history) > k else np.zeros(0)
    W = int(math.ceil(window_periods / (period or 1)) * (period or 1))
    stats[:] = [0, 0, np.inf, -np.inf, 0, 0, 0]
    region, code, P, L, S = advance(n, region, W, True)
    if code:
        return failed(_code_message(code), n)
    n_window, region_window, x_window = n, region, x.copy()
    n += W * N
    # Lyapunov averaging continues from the window on, without recording samples
    logs = [L]
    target = int(math.ceil(lyapunov_window_s / T))
    exponents, errors = np.full(4, np.nan), np.full(4, np.nan)
    lle, lle_err = math.nan, math.nan
    while lyapunov:
        done = sum(len(v) for v in logs)
        if done < target:
            region, code, _, L_more, _ = advance(n, region, target - done, False)
            if code:
                return failed(_code_message(code), n)
            n += (target - done) * N
            logs.append(L_more)
        cum = np.concatenate(logs)
        t_log = n_window * tab.h + T * np.arange(1, len(cum) + 1)
        exponents, errors = fit_exponents(t_log, cum)
        lle, lle_err = float(exponents[0]), float(errors[0])
        if lle_err <= lyapunov_rtol * abs(lle) or len(cum) * T >= lyapunov_max_s:
            break
        target = 2 * len(cum)
    floquet = None
    if period:
        motion, status, message = f"period-{period}", "ok", ""
        if lyapunov:
            M = np.eye(4)
            run(tab, x_window.copy(), n_window, region_window, period * N, M, np.zeros(4), 0, False,
                no_samples, np.zeros((period, 4)), np.zeros((period, 4)), np.zeros(7))
            mu = np.linalg.eigvals(M)
            floquet = mu[np.argsort(-np.abs(mu), kind="stable")]
    elif lle > 2 * lle_err:
        motion, status, message = "chaotic", "ok", ""
    elif abs(lle) <= max(2 * lle_err, 1e-3 * rates.min()):  # ≈ 0 against the slowest decay
        motion, status, message = "quasi-periodic", "ok", ""
    else:
        motion, status = "unclassified", "not converged"
        message = (f"Poincaré points did not repeat (period <= {MAX_PERIOD}) to rtol={rtol:g} within "
                   f"{max_transient_s:g} s and LLE {lle:.3g} ± {lle_err:.3g} 1/s is neither > 0 nor ≈ 0")
    t = (n_window + np.arange(W * N)) * tab.h
    dte = S[:, 0] * pair.rb1 - S[:, 1] * pair.rb2 - np.tile(tab.e[:-1], W)
    rate = S[:, 2] * pair.rb1 - S[:, 3] * pair.rb2 - np.tile(tab.edot[:-1], W)
    spring = pair.km * model.dead_zone(dte, pair.backlash_m)
    damping = pair.cm if pair.mesh_damping == "always" else pair.cm * (np.abs(dte) > pair.backlash_m)
    force = spring + damping * rate
    regime = classify_regime(stats[4:7]) if status == "ok" else "unclassified"
    return CaseResult(
        status=status, regime=regime, motion=motion, period=period, mesh_hz=pair.mesh_hz,
        samples_per_period=N, transient_s=transient_s,
        dte_min_m=float(stats[2]), dte_max_m=float(stats[3]),
        dte_rms_m=float(np.sqrt(np.mean(dte**2))), dte_amp_m=float(0.5 * (stats[3] - stats[2])),
        force_rms_N=float(np.sqrt(np.mean(force**2))), force_max_N=float(np.max(np.abs(force))),
        impacts_per_period={"drive": float(stats[0] / W), "back": float(stats[1] / W)},
        lle_per_s=lle, lle_error_per_s=lle_err, lyapunov_spectrum_per_s=exponents,
        floquet_multipliers=floquet, message=message,
        t_s=t, theta1_rad=S[:, 0].copy(), theta2_rad=S[:, 1].copy(),
        dtheta1_rad_s=S[:, 2].copy(), dtheta2_rad_s=S[:, 3].copy(), dte_m=dte, dte_rate_m_s=rate,
        poincare=P, final_state=x.copy(), convergence_m=convergence)


def _code_message(code: int) -> str:
    return {1: "numerical failure: non-finite or diverging state (|δ| > 1 m)",
            2: "numerical failure: more than 16 contact switches within one sample step"}[code]


def _failed_result(pair: GearPair, N: int, transient_s: float, message: str) -> CaseResult:
    empty = np.zeros(0)
    return CaseResult(
        status="failed", regime="unclassified", motion="unclassified", period=None,
        mesh_hz=pair.mesh_hz, samples_per_period=N, transient_s=transient_s,
        dte_min_m=math.nan, dte_max_m=math.nan, dte_rms_m=math.nan, dte_amp_m=math.nan,
        force_rms_N=math.nan, force_max_N=math.nan,
        impacts_per_period={"drive": math.nan, "back": math.nan},
        lle_per_s=math.nan, lle_error_per_s=math.nan, lyapunov_spectrum_per_s=np.full(4, math.nan),
        floquet_multipliers=None, message=message, t_s=empty, theta1_rad=empty, theta2_rad=empty,
        dtheta1_rad_s=empty, dtheta2_rad_s=empty, dte_m=empty, dte_rate_m_s=empty,
        poincare=np.zeros((0, 4)), final_state=np.full(4, math.nan), convergence_m=np.zeros(0))

"""Eq. (6) of the paper as a piecewise-linear system with harmonic forcing.

With q = [θ1, θ2] and δ = rb1·θ1 − rb2·θ2 − e(t), each contact state ("region": back
flank δ < −b, free δ in [−b, b], drive flank δ > b) and each stage of the mesh-stiffness
wave is linear:

    ẋ = A x + g + Re(ĝ e^{iωt}),

so the exact solution is a particular part plus a matrix exponential.  This module
builds A, g, ĝ per system (system index = stage·3 + region) and the state's geometry.

State, by shaft support (``state_kind``):

* ``grounded`` (kt1 or kt2 > 0): x = [θ1, θ2, θ̇1, θ̇2], as in eq. (6);
* ``free`` (kt1 = kt2 = 0): x = [y, θ̇1, θ̇2] with y = rb1·θ1 − rb2·θ2: the rigid-body
  angle never feeds back, so it is dropped (the rigid-body *rate* is damped by ct1, ct2);
* ``free-sdof`` (also ct1 = ct2 = 0): x = [y, ẏ], the classic single-degree-of-freedom
  gear pair m_e δ̈ + c_m δ̇ + k_m f(δ) = F_m − m_e ë, 1/m_e = rb1²/I1 + rb2²/I2.

The mesh-stiffness wave (``km_var`` > 0): with mesh phase s = (ωt mod 2π)/2π the stiffness
is k_m(1 + km_var·(2 − ε)) for s < ε − 1 (two tooth pairs) and k_m(1 − km_var·(ε − 1))
after (one pair); its mean is k_m.
"""
from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from .params import GearPair

BACK, FREE, DRIVE = 0, 1, 2
REGIONS = (BACK, FREE, DRIVE)
STATE_NAMES = {"grounded": ("θ1", "θ2", "θ̇1", "θ̇2"), "free": ("y", "θ̇1", "θ̇2"), "free-sdof": ("y", "ẏ")}


def state_kind(pair: GearPair) -> str:
    if not pair.free_shafts:
        return "grounded"
    return "free-sdof" if pair.ct1 == 0.0 and pair.ct2 == 0.0 else "free"


def dead_zone(delta_m, backlash_m):
    """f(δ) of eq. (5)."""
    delta_m = np.asarray(delta_m, dtype=float)
    return delta_m - np.minimum(np.maximum(delta_m, -backlash_m), backlash_m)


def mesh_error(pair: GearPair, t_s):
    """e(t) and ė(t) of eq. (3)."""
    phase = pair.omega_rad_s * np.asarray(t_s, dtype=float) + pair.phi
    return pair.em + pair.er * np.sin(phase), pair.er * pair.omega_rad_s * np.cos(phase)


def stiffness_factors(pair: GearPair) -> np.ndarray:
    """k_m multipliers of the stages of the mesh-stiffness wave ([1] without the wave)."""
    if pair.km_var == 0.0:
        return np.array([1.0])
    eps = pair.contact_ratio
    return np.array([1.0 + pair.km_var * (2.0 - eps), 1.0 - pair.km_var * (eps - 1.0)])


def stage_switch_fraction(pair: GearPair) -> float:
    """Mesh-period fraction at which two tooth pairs hand over to one (ε − 1)."""
    return pair.contact_ratio - 1.0


def mesh_stiffness_N_m(pair: GearPair, t_s) -> np.ndarray:
    """k_m(t) (N/m): constant, or the rectangular wave phase-locked to the mesh."""
    t_s = np.asarray(t_s, dtype=float)
    factors = stiffness_factors(pair)
    if len(factors) == 1:
        return np.full(t_s.shape, pair.km)
    s = np.mod(pair.mesh_hz * t_s, 1.0)
    return pair.km * np.where(s < stage_switch_fraction(pair), factors[0], factors[1])


def contact_vector(pair: GearPair) -> np.ndarray:
    """cd with δ = cd·x − e; the rate vector cv (δ̇ = cv·x − ė) is cd rolled by half the state."""
    kind = state_kind(pair)
    if kind == "grounded":
        return np.array([pair.rb1, -pair.rb2, 0.0, 0.0])
    return np.array([1.0, 0.0, 0.0]) if kind == "free" else np.array([1.0, 0.0])


def rate_vector(pair: GearPair) -> np.ndarray:
    kind = state_kind(pair)
    if kind == "grounded":
        return np.array([0.0, 0.0, pair.rb1, -pair.rb2])
    return np.array([0.0, pair.rb1, -pair.rb2]) if kind == "free" else np.array([0.0, 1.0])


def mesh_damping_in(pair: GearPair, region: int) -> float:
    return pair.cm if (pair.mesh_damping == "always" or region != FREE) else 0.0


def effective_mass_kg(pair: GearPair) -> float:
    """m_e with 1/m_e = rb1²/I1 + rb2²/I2 (the mass of the relative motion on the line of action)."""
    return 1.0 / (pair.rb1**2 / pair.I1 + pair.rb2**2 / pair.I2)


_KIND_CODE = {"grounded": 0, "free": 1, "free-sdof": 2}


def region_systems(pair: GearPair):
    """(A, g, ĝ) of every linear system, stacked: index stage·3 + region (BACK, FREE, DRIVE)."""
    cm_free = pair.cm if pair.mesh_damping == "always" else 0.0
    return _systems(_KIND_CODE[state_kind(pair)], pair.I1, pair.I2, pair.rb1, pair.rb2, pair.kt1, pair.kt2,
                    pair.ct1, pair.ct2, pair.cm, cm_free, pair.km, stiffness_factors(pair), pair.T1, pair.T2,
                    pair.em, pair.backlash_m, pair.er, pair.phi, pair.omega_rad_s)


@njit(cache=True)  # compiled: built once per case, and as plain array code it cost more than the propagation
def _systems(kind, I1, I2, rb1, rb2, kt1, kt2, ct1, ct2, cm, cm_free, km, factors, T1, T2, em, b, er, phi, omega):
    """In q = [θ1, θ2] with M = diag(I1, I2), c = [rb1, −rb2] and per contact state the mesh
    stiffness k (0 in the dead zone) and damping d: K = diag(kt) + k c cᵀ, C = diag(ct) + d c cᵀ,
    forcing f = [T1, −T2] + c (k (e_m ± b) + k ẽ + d ė) with e − e_m = Re(−i·er·e^{i(ωt+φ)}) and
    ė = Re(ω·er·e^{i(ωt+φ)}).  kind 0: x = [q, q̇]; 1 (free shafts): x = [y, q̇], ẏ = c·q̇;
    2 (also ct = 0): x = [y, ẏ], ÿ = c·M⁻¹f − (d ẏ + k y)/m_e."""
    n = 4 - kind
    R = 3 * len(factors)
    A = np.zeros((R, n, n))
    g = np.zeros((R, n))
    gh = np.zeros((R, n), dtype=np.complex128)
    m = np.array([I1, I2])
    c = np.array([rb1, -rb2])
    kt, ct = np.array([kt1, kt2]), np.array([ct1, ct2])
    me = 1.0 / (rb1 * rb1 / I1 + rb2 * rb2 / I2)
    harmonic = er * np.exp(1j * phi)
    for r in range(R):
        region = r % 3
        k = km * factors[r // 3] * (0.0 if region == FREE else 1.0)
        d = cm_free if region == FREE else cm
        f0 = k * (em + (region - 1) * b)  # region − 1: −1 back flank, 0 free, +1 drive flank
        f1 = harmonic * (d * omega - 1j * k)
        if kind == 2:
            A[r, 0, 1] = 1.0
            A[r, 1, 0] = -k / me
            A[r, 1, 1] = -d / me
            g[r, 1] = T1 * rb1 / I1 + T2 * rb2 / I2 + f0 / me
            gh[r, 1] = f1 / me
            continue
        off = n - 2  # first rate index
        for i in range(2):
            if kind == 0:
                A[r, i, 2 + i] = 1.0
                for j in range(2):
                    A[r, 2 + i, j] = -(kt[i] * (i == j) + k * c[i] * c[j]) / m[i]
            else:
                A[r, 0, 1 + i] = c[i]
                A[r, 1 + i, 0] = -k * c[i] / m[i]
            for j in range(2):
                A[r, off + i, off + j] = -(ct[i] * (i == j) + d * c[i] * c[j]) / m[i]
            g[r, off + i] = ((T1 if i == 0 else -T2) + c[i] * f0) / m[i]
            gh[r, off + i] = c[i] * f1 / m[i]
    return A, g, gh


def region_system(pair: GearPair, region: int, stage: int = 0):
    """(A, g, ĝ) of the linear system valid in one contact state (and stiffness stage)."""
    A, g, g_hat = region_systems(pair)
    return A[3 * stage + region], g[3 * stage + region], g_hat[3 * stage + region]


def region_of(delta_m: float, backlash_m: float) -> int:
    if delta_m > backlash_m:
        return DRIVE
    if delta_m < -backlash_m:
        return BACK
    return FREE


def static_equilibrium(pair: GearPair, rest: np.ndarray | None = None, drift: np.ndarray | None = None) -> np.ndarray:
    """Rest state under the mean load (e = e_m): the unique region-consistent fixed point
    of the first stiffness stage (free shafts: steady rigid rotation, the mesh deflected by
    the mean load).  rest, drift: constant particular solutions x_c and their secular
    rates of the systems (from the kernel's tables), if already computed."""
    if rest is None:
        A, g, _ = region_systems(pair)
        rest, drift = np.zeros_like(g), np.zeros_like(g)
        for i, (a, b) in enumerate(zip(A, g)):
            try:
                rest[i] = -np.linalg.solve(a, b)
            except np.linalg.LinAlgError:  # free flight of free shafts: no rest state there
                rest[i], drift[i] = -np.linalg.lstsq(a, b, rcond=None)[0], 1.0
    c = contact_vector(pair)
    for region in (DRIVE, FREE, BACK):
        if (drift is None or not drift[region].any()) and region_of(c @ rest[region] - pair.em,
                                                                     pair.backlash_m) == region:
            return rest[region].copy()
    # Only reachable exactly on a boundary; the free solution is then consistent.
    return rest[FREE].copy()


def rhs(pair: GearPair, t_s: float, x: np.ndarray) -> np.ndarray:
    """Plain right-hand side of eq. (6) on [θ1, θ2, θ̇1, θ̇2], for checks (the solver does not use it)."""
    e, e_dot = mesh_error(pair, t_s)
    delta = pair.rb1 * x[0] - pair.rb2 * x[1] - e
    region = region_of(delta, pair.backlash_m)
    force = float(mesh_stiffness_N_m(pair, t_s)) * float(dead_zone(delta, pair.backlash_m)) + mesh_damping_in(
        pair, region) * (pair.rb1 * x[2] - pair.rb2 * x[3] - e_dot)
    return np.array([x[2], x[3],
                     (pair.T1 - pair.ct1 * x[2] - pair.kt1 * x[0] - pair.rb1 * force) / pair.I1,
                     (-pair.T2 - pair.ct2 * x[3] - pair.kt2 * x[1] + pair.rb2 * force) / pair.I2])


def natural_frequencies_hz(pair: GearPair, region: int = DRIVE) -> np.ndarray:
    """Undamped natural frequencies of one contact state at the mean stiffness (Hz, ascending);
    free shafts: 0 (the rigid-body rotation) and the mesh mode."""
    stiff = pair.km if region != FREE else 0.0
    return _natural_frequencies_hz(pair.I1, pair.I2, pair.rb1, pair.rb2, pair.kt1, pair.kt2, stiff).copy()


@functools.lru_cache(maxsize=256)  # a grid or a sweep asks again and again for the same few
def _natural_frequencies_hz(I1, I2, rb1, rb2, kt1, kt2, km):
    s = 1.0 / np.sqrt([I1, I2])
    c = np.array([rb1, -rb2])
    K = np.diag([kt1, kt2]) + km * np.outer(c, c)
    w2 = np.linalg.eigvalsh(K * s[:, None] * s[None, :])
    return np.sqrt(np.abs(w2)) / (2 * np.pi)


def state_scale_m(pair: GearPair) -> np.ndarray:
    """Per-component factors that turn a state difference into metres on the line of action
    (rates over ω), so one tolerance in metres applies to the whole state."""
    w = pair.omega_rad_s
    kind = state_kind(pair)
    if kind == "grounded":
        return np.array([pair.rb1, pair.rb2, pair.rb1 / w, pair.rb2 / w])
    return np.array([1.0, pair.rb1 / w, pair.rb2 / w]) if kind == "free" else np.array([1.0, 1.0 / w])


def angles_of(pair: GearPair, states: np.ndarray) -> dict:
    """Named angle and rate columns of a state array (rows: samples).  Free shafts: in the
    frame that turns with the gear (θ2 = 0, so θ1 = y/rb1); with ct1 = ct2 = 0 also the
    rates are relative (θ̇2 = 0, θ̇1 = ẏ/rb1): the pair as a whole may accelerate."""
    states = np.asarray(states, dtype=float)
    kind = state_kind(pair)
    zero = np.zeros(len(states))
    if kind == "grounded":
        cols = states[:, 0], states[:, 1], states[:, 2], states[:, 3]
    elif kind == "free":
        cols = states[:, 0] / pair.rb1, zero, states[:, 1], states[:, 2]
    else:
        cols = states[:, 0] / pair.rb1, zero, states[:, 1] / pair.rb1, zero
    return {name: np.array(col) for name, col in zip(("theta1_rad", "theta2_rad", "dtheta1_rad_s", "dtheta2_rad_s"), cols)}


def mesh_force_N(pair: GearPair, dte_m, dte_rate_m_s, t_s) -> np.ndarray:
    """Total mesh force k_m(t) f(δ) + c δ̇ along the line of action (N); c = c_m always, or
    only in contact with ``mesh_damping: contact``."""
    dte_m = np.asarray(dte_m, dtype=float)
    spring = (pair.km if pair.km_var == 0.0 else mesh_stiffness_N_m(pair, t_s)) * dead_zone(dte_m, pair.backlash_m)
    damping = pair.cm if pair.mesh_damping == "always" else pair.cm * (np.abs(dte_m) > pair.backlash_m)
    return spring + damping * np.asarray(dte_rate_m_s, dtype=float)


def stroboscopic_dte(pair: GearPair, poincare: np.ndarray):
    """(δ, δ̇) at the stroboscopic instants t = j·T from the section states (rows)."""
    P = np.asarray(poincare, dtype=float).reshape(-1, len(contact_vector(pair)))
    delta = P @ contact_vector(pair) - pair.em - pair.er * np.sin(pair.phi)
    rate = P @ rate_vector(pair) - pair.er * pair.omega_rad_s * np.cos(pair.phi)
    return delta, rate


def trace_per_s(pair: GearPair, region: int = DRIVE) -> float:
    """Trace of A in one contact state of the state actually integrated (reduced for free shafts)."""
    A, _, _ = region_system(pair, region)
    return float(np.trace(A))


def static_mesh_deflection_m(pair: GearPair) -> float:
    """Free shafts: δ of the static mesh load F_m = m_e (rb1 T1/I1 + rb2 T2/I2), k_m f(δ) = F_m."""
    F = effective_mass_kg(pair) * (pair.rb1 * pair.T1 / pair.I1 + pair.rb2 * pair.T2 / pair.I2)
    return F / pair.km + math.copysign(pair.backlash_m, F) if F != 0.0 else 0.0

"""Eq. (6) of the paper as a piecewise-linear system with harmonic forcing.

With x = [θ1, θ2, θ̇1, θ̇2] and δ = rb1·θ1 − rb2·θ2 − e(t), each contact state
("region": back flank δ < −b, free δ in [−b, b], drive flank δ > b) is linear:

    ẋ = A_r x + g_r + Re(ĝ_r e^{iωt}),

so the exact solution is a particular harmonic part plus a matrix exponential.  This
module builds A_r, g_r, ĝ_r and the particular solution; the solver propagates them.
"""
from __future__ import annotations

import numpy as np

from .params import GearPair

BACK, FREE, DRIVE = 0, 1, 2
REGIONS = (BACK, FREE, DRIVE)
STATE_NAMES = ("θ1", "θ2", "θ̇1", "θ̇2")


def dead_zone(delta_m, backlash_m):
    """f(δ) of eq. (5)."""
    delta_m = np.asarray(delta_m, dtype=float)
    return np.where(delta_m > backlash_m, delta_m - backlash_m,
                    np.where(delta_m < -backlash_m, delta_m + backlash_m, 0.0))


def mesh_error(pair: GearPair, t_s):
    """e(t) and ė(t) of eq. (3)."""
    phase = pair.omega_rad_s * np.asarray(t_s, dtype=float) + pair.phi
    return pair.em + pair.er * np.sin(phase), pair.er * pair.omega_rad_s * np.cos(phase)


def contact_vector(pair: GearPair) -> np.ndarray:
    """c with δ = c·x − e for x = [θ1, θ2, θ̇1, θ̇2]; c shifted by two gives δ̇."""
    return np.array([pair.rb1, -pair.rb2, 0.0, 0.0])


def mesh_damping_in(pair: GearPair, region: int) -> float:
    return pair.cm if (pair.mesh_damping == "always" or region != FREE) else 0.0


def _mass_stiffness_damping(pair: GearPair):
    """M (diagonal), K_r and C_r of the three contact states, stacked (BACK, FREE, DRIVE)."""
    M = np.array([pair.I1, pair.I2])
    c = np.array([pair.rb1, -pair.rb2])
    cc = np.outer(c, c)
    stiff = np.array([pair.km, 0.0, pair.km])
    damp = np.array([pair.cm, pair.cm if pair.mesh_damping == "always" else 0.0, pair.cm])
    K = np.diag([pair.kt1, pair.kt2])[None] + stiff[:, None, None] * cc[None]
    C = np.diag([pair.ct1, pair.ct2])[None] + damp[:, None, None] * cc[None]
    return M, c, stiff, damp, K, C


def region_systems(pair: GearPair):
    """(A, g, ĝ) of the linear systems of the three contact states, stacked (BACK, FREE, DRIVE)."""
    M, c, stiff, damp, K, C = _mass_stiffness_damping(pair)
    A = np.zeros((3, 4, 4))
    A[:, :2, 2:] = np.eye(2)
    A[:, 2:, :2] = -K / M[None, :, None]
    A[:, 2:, 2:] = -C / M[None, :, None]
    sign_b = np.array([-1.0, 0.0, 1.0])
    force_const = np.array([pair.T1, -pair.T2])[None] + c[None] * (stiff * (pair.em + sign_b * pair.backlash_m))[:, None]
    # e − e_m = Re(−i·er·e^{i(ωt+φ)}),  ė = Re(ω·er·e^{i(ωt+φ)})
    force_hat = c[None] * (pair.er * np.exp(1j * pair.phi) * (damp * pair.omega_rad_s - 1j * stiff))[:, None]
    g = np.concatenate([np.zeros((3, 2)), force_const / M], axis=1)
    g_hat = np.concatenate([np.zeros((3, 2), complex), force_hat / M], axis=1)
    return A, g, g_hat


def region_system(pair: GearPair, region: int):
    """(A, g, ĝ) of the linear system valid in one contact state."""
    A, g, g_hat = region_systems(pair)
    return A[region], g[region], g_hat[region]


def particular_solution(A, g, g_hat, omega_rad_s):
    """x_p(t) = x_c + Re(x̂ e^{iωt}) solving ẋ = A x + g + Re(ĝ e^{iωt}) (A may be a stack)."""
    x_const = -np.linalg.solve(A, g[..., None])[..., 0]
    eye = np.eye(A.shape[-1])
    x_hat = np.linalg.solve(1j * omega_rad_s * eye - A, g_hat[..., None])[..., 0]
    return x_const, x_hat


def region_of(delta_m: float, backlash_m: float) -> int:
    if delta_m > backlash_m:
        return DRIVE
    if delta_m < -backlash_m:
        return BACK
    return FREE


def static_equilibrium(pair: GearPair, rest: np.ndarray | None = None) -> np.ndarray:
    """Rest state under the mean load (e = e_m): the unique region-consistent fixed point.
    rest: the fixed points −A_r⁻¹ g_r of the three contact states, if already computed."""
    c = contact_vector(pair)
    if rest is None:
        A, g, _ = region_systems(pair)
        rest = -np.linalg.solve(A, g[..., None])[..., 0]
    for region in (DRIVE, FREE, BACK):
        if region_of(c @ rest[region] - pair.em, pair.backlash_m) == region:
            return rest[region]
    # Only reachable exactly on a boundary; the free solution is then consistent.
    return rest[FREE]


def rhs(pair: GearPair, t_s: float, x: np.ndarray) -> np.ndarray:
    """Plain right-hand side of eq. (6), for checks and plotting (the solver does not use it)."""
    e, e_dot = mesh_error(pair, t_s)
    delta = pair.rb1 * x[0] - pair.rb2 * x[1] - e
    region = region_of(delta, pair.backlash_m)
    force = pair.km * float(dead_zone(delta, pair.backlash_m)) + mesh_damping_in(pair, region) * (
        pair.rb1 * x[2] - pair.rb2 * x[3] - e_dot)
    return np.array([x[2], x[3],
                     (pair.T1 - pair.ct1 * x[2] - pair.kt1 * x[0] - pair.rb1 * force) / pair.I1,
                     (-pair.T2 - pair.ct2 * x[3] - pair.kt2 * x[1] + pair.rb2 * force) / pair.I2])


def natural_frequencies_hz(pair: GearPair, region: int = DRIVE) -> np.ndarray:
    """Undamped natural frequencies of one contact state (Hz, ascending)."""
    M, _, _, _, K, _ = _mass_stiffness_damping(pair)
    s = 1.0 / np.sqrt(M)
    w2 = np.linalg.eigvalsh(K[region] * s[:, None] * s[None, :])
    return np.sqrt(np.abs(w2)) / (2 * np.pi)


def state_scale_m(pair: GearPair) -> np.ndarray:
    """Per-component factors that turn a state difference into metres on the line of action
    (velocities over ω), so one tolerance in metres applies to the whole state."""
    return np.array([pair.rb1, pair.rb2, pair.rb1 / pair.omega_rad_s, pair.rb2 / pair.omega_rad_s])


def angles_of(pair: GearPair, states: np.ndarray) -> dict:
    """Named angle and rate columns of a state array (rows: samples)."""
    return {"theta1_rad": states[:, 0].copy(), "theta2_rad": states[:, 1].copy(),
            "dtheta1_rad_s": states[:, 2].copy(), "dtheta2_rad_s": states[:, 3].copy()}


def mesh_force_N(pair: GearPair, dte_m, dte_rate_m_s) -> np.ndarray:
    """Total mesh force k_m f(δ) + c δ̇ along the line of action (N); c = c_m always, or only
    in contact with ``mesh_damping: contact``."""
    dte_m = np.asarray(dte_m, dtype=float)
    spring = pair.km * dead_zone(dte_m, pair.backlash_m)
    damping = pair.cm if pair.mesh_damping == "always" else pair.cm * (np.abs(dte_m) > pair.backlash_m)
    return spring + damping * np.asarray(dte_rate_m_s, dtype=float)


def stroboscopic_dte(pair: GearPair, poincare: np.ndarray):
    """(δ, δ̇) at the stroboscopic instants t = j·T from the section states (rows)."""
    P = np.asarray(poincare, dtype=float).reshape(-1, 4)
    delta = P[:, 0] * pair.rb1 - P[:, 1] * pair.rb2 - pair.em - pair.er * np.sin(pair.phi)
    rate = P[:, 2] * pair.rb1 - P[:, 3] * pair.rb2 - pair.er * pair.omega_rad_s * np.cos(pair.phi)
    return delta, rate

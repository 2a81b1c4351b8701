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


def region_system(pair: GearPair, region: int):
    """(A, g, ĝ) of the linear system valid in one contact state."""
    M = np.array([pair.I1, pair.I2])
    c = np.array([pair.rb1, -pair.rb2])
    stiff = 0.0 if region == FREE else pair.km
    sign_b = {BACK: -1.0, FREE: 0.0, DRIVE: 1.0}[region]
    cm = mesh_damping_in(pair, region)
    K = np.diag([pair.kt1, pair.kt2]) + stiff * np.outer(c, c)
    C = np.diag([pair.ct1, pair.ct2]) + cm * np.outer(c, c)
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    A[2:, :2] = -K / M[:, None]
    A[2:, 2:] = -C / M[:, None]
    force_const = np.array([pair.T1, -pair.T2]) + c * stiff * (pair.em + sign_b * pair.backlash_m)
    # e − e_m = Re(−i·er·e^{i(ωt+φ)}),  ė = Re(ω·er·e^{i(ωt+φ)})
    force_hat = c * pair.er * np.exp(1j * pair.phi) * (cm * pair.omega_rad_s - 1j * stiff)
    g = np.concatenate([np.zeros(2), force_const / M])
    g_hat = np.concatenate([np.zeros(2, complex), force_hat / M])
    return A, g, g_hat


def particular_solution(A, g, g_hat, omega_rad_s):
    """x_p(t) = x_c + Re(x̂ e^{iωt}) solving ẋ = A x + g + Re(ĝ e^{iωt})."""
    x_const = -np.linalg.solve(A, g)
    x_hat = np.linalg.solve(1j * omega_rad_s * np.eye(4) - A, g_hat)
    return x_const, x_hat


def region_of(delta_m: float, backlash_m: float) -> int:
    if delta_m > backlash_m:
        return DRIVE
    if delta_m < -backlash_m:
        return BACK
    return FREE


def static_equilibrium(pair: GearPair) -> np.ndarray:
    """Rest state under the mean load (e = e_m): the unique region-consistent fixed point."""
    c = contact_vector(pair)
    for region in (DRIVE, FREE, BACK):
        A, g, _ = region_system(pair, region)
        x = -np.linalg.solve(A, g)
        if region_of(c @ x - pair.em, pair.backlash_m) == region:
            return x
    # Only reachable exactly on a boundary; the free solution is then consistent.
    A, g, _ = region_system(pair, FREE)
    return -np.linalg.solve(A, g)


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
    A, _, _ = region_system(pair.replace(ct1=0.0, ct2=0.0, cm=0.0), region)
    w = np.sqrt(np.abs(np.linalg.eigvals(A[2:, :2] * -1.0)))
    return np.sort(w) / (2 * np.pi)

"""Numba kernel: exact piecewise propagation of a gear train, with tangent dynamics.

Within one linear system (a contact state of every mesh and a stage of every stiffness wave)
the solution is x(t) = x_p(t) + exp(A s)(x0 − x_p(t0)), so a sample step of length h = T0/N is
one matrix-vector product (no truncation error).  A step that may change a mesh's contact
state is re-done in modal form, x_p + Re(V e^{Λs} V⁻¹ (x0 − x_p)), where crossings of
δ_j = ±b_j and extrema of δ_j are roots of short sums of exponentials, located to machine
precision.  The stiffness waves switch at known instants inside a step (no saltation).

A train with M meshes has 3^M contact states: a system's tables are built when it is first
visited and kept.  The
compiled loop returns ``MISSING`` with the system it needs, untouched since the start of the
step; the Python wrapper builds it and resumes there.

Python API (everything a caller needs; the compiled loop ``_run`` stays private):

``build_tables(system, samples_per_T0) -> Tables``
    a train's (or pair's) tables for N samples per fundamental period T0;
``propagate(tab, x, n0, code, periods) -> Flow``
    advance whole fundamental periods, stroboscopic points included;
``monodromy(tab, x, n0, code, periods) -> Flow``
    the same with the Jacobian of the flow (saltation matrices included);
``benettin(tab, x, n0, code, periods, Y, log_r, qr_every) -> Flow``
    tangent dynamics with QR re-orthonormalisation (Lyapunov spectrum);
``record_window(tab, x, n0, code, periods[, Y, log_r, qr_every, steps]) -> Window``
    samples, exact DTE extremes, contact onsets and visited contact states per mesh;
``shoot(tab, x_guess, k, scale, tol_stop, tol_accept, max_iter)``
    Newton on P^k(x) = x;
``torque_ramp(tab, G, T0)``, ``set_torque_ramp(tab, ramp, T, Tdot)``, ``ramp_run(tab, ramp, x, code, knots, knot_steps, knot_s[, progress])``
    input torques linear in time between knots, propagated exactly (notes above ``TorqueRamp``).

``code`` is the contact code Σ_j state_j·3^j (:mod:`gearstudy.gearbox.model`; the pair: the region).
Phases are kept as integers ((p·n) mod N over N) so long runs do not lose digits in ωt.

The status of a run: ``OK`` (0), ``DIVERGED`` (1: non-finite, or |δ| > ``BLOWUP_M`` = 1 m at a
period end), ``TOO_MANY_SWITCHES`` (2: more than ``MAX_CROSSINGS_PER_STEP`` = 16 contact
switches per mesh within one step); ``STATUS_MESSAGES`` words them.  Numerical failures are
returned as a status, never raised.
"""
from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
from numba import njit

from gearstudy.core.errors import InputError
from gearstudy.dynamics.lyapunov import qr_reorthonormalize
from gearstudy.gearbox import model
from gearstudy.gearbox.model import BACK, DRIVE, FREE

MAX_CROSSINGS_PER_STEP = 16  # per mesh, a step is ≤ 1/16 of the fastest period: more is a numerical failure
BLOWUP_M = 1.0  # |δ| beyond a metre is not a gear any more: report failure
OK, DIVERGED, TOO_MANY_SWITCHES, MISSING, HANDED_BACK = 0, 1, 2, 3, 4
# System keys inside the compiled loop: (stage·STAGE_MULT + Σ_j state_j·W_j) mod 2^64, masked to 62 bits.
# Up to EXACT_MESHES meshes W_j = 3^j and the contact part is the exact contact code; beyond, W_j are
# fixed pseudo-random odd 62-bit numbers (a hash). Every lookup compares the slot's stored contact
# states and stage with the current ones, so a collision costs a probe, never a wrong system.
EXACT_MESHES = 39          # 3^39 < 2^63: the contact code of up to 39 meshes is an int64
KEY_MASK = (1 << 62) - 1
MAX_WAVED_MESHES = 62      # the stiffness stages of the rectangular waves are bits of an int64
STATUS_MESSAGES = {
    DIVERGED: "numerical failure: non-finite or diverging state (|δ| > 1 m)",
    TOO_MANY_SWITCHES: f"numerical failure: more than {MAX_CROSSINGS_PER_STEP} contact switches within one sample step",
}


# A compiled helper that only compiled code calls gets no Python or C entry point: each would unbox
# all of Data's fields, and the wrappers were ~5 s of a cold start.  Calling one from Python crashes.
_compiled_only = njit(cache=True, error_model="numpy", no_cpython_wrapper=True, no_cfunc_wrapper=True)
# A helper that allocates nothing and returns no array borrows its arguments: compiled with NRT it
# increfs and decrefs every array of Data (~20 atomic operations each) at every call, which was a
# third of a train's run time (perf: NRT_incref/NRT_decref); without NRT it touches no refcount.
# What it calls is compiled the same way, so nothing below it may allocate.
_borrowing = njit(cache=True, error_model="numpy", no_cpython_wrapper=True, no_cfunc_wrapper=True, _nrt=False)


# layouts of the grouped arrays of Data (one array per role keeps the compiled calls cheap)
EM, ER, PHI, BACKLASH, SWITCH, OMEGA, AMPLITUDE, LAG, COS_PHI, SIN_PHI = range(10)  # Data.mesh[r, ·]
HARMONIC, PERIODS, WEIGHT, WAVED, OWNER, RADIX = range(6)  # Data.mesh_i[r, ·]
SYS_A, SYS_EXP, SYS_AN, RAMP_S, RAMP_W, RAMP_Z, RAMP_WG = range(7)  # Data.mat[slot, ·]: A, exp(A h), the slow
#   block's A_N; a torque ramp's S, W, Z and W_N G
VEC_G, VEC_XC, VEC_XV, VEC_WEIGHT, VEC_P0, VEC_P1, VEC_P2, VEC_XC0, VEC_XV0, VEC_GN, VEC_GN0, VEC_GD, VEC_QH = range(13)
#   Data.vec[slot, ·]; the slow block's forcing W_N g (now, as built) and its rate, and its forced step response
MODAL_V, MODAL_VINV = 0, 1                           # Data.modal[slot, ·]
HV_G, HV_X = 0, 1                                    # Data.hvec[slot, ·, h]: ĝ_h, x̂_h
PR_DC, PR_DV, PR_VC, PR_VV, PR_DA, PR_VA = range(6)  # Data.proj[slot, ·, j]
HP_D, HP_V = 0, 1                                    # Data.hproj[slot, ·, h, j]
MP_D, MP_V = 0, 1                                    # Data.mproj[slot, ·, j, mode]
TQ_0, TQ_T, TQ_RATE = 0, 1, 2                        # Data.torques[·]
FK_KM, FK_TWO, FK_ONE, FK_CM, FK_CONTACT, FK_LAG = range(6)  # ramp_run's ``forces`` columns
FORCE_COLUMNS = 6
FLAG_COLUMNS = 3  # per mesh, _run's per-step flags after the state: back touched, region at the step start, drive touched
TABULATE_LIMIT = 1 << 22   # phases and mesh errors tabulated per sample up to N·(H + M) entries


class Data(NamedTuple):
    """What the compiled loop reads.  Per mesh j (M), per harmonic h (H), per built system
    (slot, S); k indexes the sample instant t = k·h in the fundamental period.

    One array per role keeps the compiled calls cheap: every array of Data costs each compiled
    call its arguments.  The index constants (``EM``, ``ER``, …, ``SYS_A``, ``VEC_G``, …) name the
    rows of the grouped arrays; the source's comments give each layout in full.

    Attributes
    ----------
    N : int
        Samples (steps) per fundamental period T0.
    h : float
        Step length (s).
    omega0 : float
        Fundamental angular frequency 2π/T0 (rad/s).
    contact_damping : int
        1: c_m acts only in contact, so crossings need a saltation matrix.
    n_angles : int
        Leading state components that are angles (the rest: rates).
    stage_mult : int
        System key = (stage code·stage_mult + Σ_j state_j·W_j) & KEY_MASK (3^M and the exact contact
        code for up to EXACT_MESHES meshes).
    tabulated : int
        1: ``wave`` and ``err`` hold every sample (else computed from the integer phase).
    any_waved : int
        1: some mesh has a stiffness wave.
    ramped : int
        1: a torque ramp (:func:`set_torque_ramp`) drives the particular solution; 0: as built.
    harm : numpy.ndarray
        (H,) harmonic multiples p_h of the fundamental.
    mesh : numpy.ndarray
        (M + K, 8) per mesh: EM, ER, PHI, BACKLASH (m, m, rad, m), SWITCH (ε − 1), OMEGA (rad/s),
        AMPLITUDE (m: e_r + Σ e_n), LAG (the stiffness wave's km_lag in 1/N of the mesh period);
        rows M.., one per ``te_harmonics`` term.
    mesh_i : numpy.ndarray
        (M + K, 6) HARMONIC index, PERIODS in T0, WEIGHT W_j of the system key, WAVED, OWNER, RADIX.
    cd, cv : numpy.ndarray
        (M, nx) δ_j = cd_j·x − e_j, δ̇_j = cv_j·x − ė_j.
    wave : numpy.ndarray
        (N+1, H, 2) cos, sin of the harmonic angles at the samples (tabulated; else empty).
    err : numpy.ndarray
        (N+1, M, 2) e_j (m), ė_j (m/s) at the samples (tabulated; else empty).
    hash : numpy.ndarray
        (2, cap) open addressing: system key (−1: empty), its slot.
    mat : numpy.ndarray
        (S, 3, nx, nx) SYS_A: the system matrix, SYS_EXP: exp(A h), SYS_AN: the slow block's
        A_N (top left); with a torque ramp (S, 7, nx, nx), also RAMP_S, RAMP_W, RAMP_Z, RAMP_WG.
    vec : numpy.ndarray
        (S, 13, nx) the constant forcing g, the particular solution's constant, drift and
        quadratic parts, the mode weights, the ramp's parts, and the slow block's forcing.
    lam : numpy.ndarray
        (S, nx) eigenvalues of A (complex, 1/s).
    modal : numpy.ndarray
        (S, 2, nx, nx) eigenvectors (columns) and their inverse.
    modes : numpy.ndarray
        (S, nx + 2) number of representative modes, their eigenvalue indices, and a torque-ramp
        stamp.
    hvec : numpy.ndarray
        (S, 2, H, nx) the harmonic forcing ĝ_h and its particular solution x̂_h (complex).
    proj : numpy.ndarray
        (S, 6, M) δ and δ̇ projections of the particular solution's parts.
    hproj : numpy.ndarray
        (S, 2, H, M) δ and δ̇ projections of x̂_h (complex), less mesh j's te_harmonics terms.
    mproj : numpy.ndarray
        (S, 2, M, nx) cd_j·V, cv_j·V (complex).
    torques : numpy.ndarray
        (3, q) a torque ramp's torques as built (N·m), at the block's τ = 0 (N·m) and its rate Ṫ
        (N·m/s); q = 0 without.
    """

    N: int                 # samples (steps) per fundamental period T0
    h: float               # step length (s)
    omega0: float          # fundamental angular frequency 2π/T0 (rad/s)
    contact_damping: int   # 1: c_m acts only in contact, so crossings need a saltation matrix
    n_angles: int          # leading state components that are angles (the rest: rates)
    stage_mult: int        # system key = (stage code·stage_mult + Σ_j state_j·W_j) & KEY_MASK
    tabulated: int         # 1: wave and err hold every sample (else computed from the integer phase)
    any_waved: int         # 1: some mesh has a stiffness wave
    ramped: int            # 1: a torque ramp (set_torque_ramp): x_p = VEC_P0 + VEC_P1·τ + VEC_P2·τ² + harmonics,
                           #   τ from the call's first step (VEC_XC, VEC_XV are rebased to τ at every piece
                           #   start: the value and slope there); 0: as built
    harm: np.ndarray       # (H,) harmonic multiples p_h of the fundamental
    mesh: np.ndarray       # (M + K, 8) row j < M, mesh j: EM, ER, PHI, BACKLASH (m, m, rad, m), SWITCH (ε − 1),
                           #   OMEGA (rad/s), AMPLITUDE (m: e_r + Σ e_n, the error's scale), LAG (the stiffness
                           #   wave's km_lag, in units of 1/N of the mesh period); rows M.., one per
                           #   te_harmonics term e_n sin(n ω_j t + φ_n) (K = 0 without): ER e_n, PHI φ_n, OMEGA
                           #   n ω_j, the rest 0.  Rows, not arrays of their own: every array of Data costs each
                           #   compiled call its arguments
    mesh_i: np.ndarray     # (M + K, 6) HARMONIC index, PERIODS in T0, WEIGHT W_j of the key, WAVED (0/1: the rectangular
                           #   wave), OWNER: the mesh j (a term's row: the mesh it belongs to), RADIX: the period L
                           #   (steps) of the smooth waves' joint phases on a smooth mesh, 0 else (_stage_events)
    cd: np.ndarray         # (M, nx) δ_j = cd_j·x − e_j
    cv: np.ndarray         # (M, nx) δ̇_j = cv_j·x − ė_j
    wave: np.ndarray       # (N+1, H, 2) cos, sin of the harmonic angles at the samples (tabulated)
    err: np.ndarray        # (N+1, M, 2) e_j, ė_j at the samples (tabulated)
    hash: np.ndarray       # (2, cap) open addressing: system key (−1: empty), its slot
    mat: np.ndarray        # (S, 3, nx, nx) SYS_A: system matrix, SYS_EXP: exp(A h), SYS_AN: the slow block's
                           #   A_N = W_N A U_N (top left d × d); with a torque ramp (S, 7, nx, nx), RAMP_S, RAMP_W,
                           #   RAMP_Z, RAMP_WG (W_N G) in the first q columns (q torques: torque_ramp)
    vec: np.ndarray        # (S, 13, nx) VEC_G: constant forcing g; particular solution x_p = VEC_XC +
                           #   VEC_XV·s + VEC_P2·s² + Re Σ_h x̂_h e^{i p_h ω0 t} (VEC_XV ≠ 0 only for a damped
                           #   free flight without restoring force: the secular drift, s from the piece start;
                           #   VEC_P2 ≠ 0 only for such a flight under a torque ramp); VEC_WEIGHT: 1 for a real
                           #   mode, 2 for a conjugate pair (Re of one member, doubled), −1 for a member of the
                           #   slow block; VEC_P0, VEC_P1: the ramp's constant and linear parts at τ = 0 (read only
                           #   when ramped); VEC_XC0, VEC_XV0: VEC_XC, VEC_XV as built (a ramp's x_c0, x_v0);
                           #   VEC_GN, VEC_GD: the slow block's forcing W_N g and its rate (now), VEC_GN0: W_N g
                           #   as built, VEC_QH: its forced response over a step, U_N h φ1(A_N h) W_N g
    lam: np.ndarray        # (S, nx) eigenvalues of A (complex)
    modal: np.ndarray      # (S, 2, nx, nx) MODAL_V: eigenvectors (columns), MODAL_VINV: their inverse
    modes: np.ndarray      # (S, nx + 2) number of representative modes (one per real eigenvalue or
                           #   conjugate pair), then their eigenvalue indices; last (MODES_STAMP): 1 where
                           #   VEC_P0..P2 are the current torque-ramp block's (set when the loop meets the slot)
    hvec: np.ndarray       # (S, 2, H, nx) HV_G: harmonic forcing ĝ_h, HV_X: x̂_h (complex)
    proj: np.ndarray       # (S, 6, M) cd_j·xc, cd_j·xv, cv_j·xc, cv_j·xv, cd_j·p2, cv_j·p2
    hproj: np.ndarray      # (S, 2, H, M) cd_j·x̂_h, cv_j·x̂_h (complex), less mesh j's te_harmonics terms at h
    mproj: np.ndarray      # (S, 2, M, nx) cd_j·V, cv_j·V (complex)
    torques: np.ndarray    # (3, q) a torque ramp's TQ_0: the torques the tables were built with, TQ_T: the
                           #   block's at τ = 0, TQ_RATE: its Ṫ (per s); q = 0 without.  Ramp tables ride in
                           #   mat, vec and modes: each array of Data costs every compiled call (cold start)


class Flow(NamedTuple):
    """Result of propagate / monodromy / benettin (the state itself is advanced in place).

    Attributes
    ----------
    region : int
        Contact code at the end.
    status : int
        ``OK``, ``DIVERGED`` or ``TOO_MANY_SWITCHES``.
    poincare : numpy.ndarray
        (periods, nx) state at every fundamental-period end.
    jacobian : numpy.ndarray
        (nx, nx) d x_end / d x_start (monodromy); Q of the QR, the tangent basis (benettin); empty
        for propagate.
    cum_log : numpy.ndarray
        (periods, nx) running Σ log R_ii at every period end (benettin); empty otherwise.
    """

    region: int            # contact code at the end
    status: int            # OK, DIVERGED or TOO_MANY_SWITCHES
    poincare: np.ndarray   # (periods, nx) state at every fundamental-period end
    jacobian: np.ndarray   # (nx, nx) d x_end / d x_start (monodromy); Q of the QR (benettin)
    cum_log: np.ndarray    # (periods, nx) running Σ log R_ii at every period end (benettin)


class Window(NamedTuple):
    """Result of record_window over whole fundamental periods; per-mesh arrays (M,).

    Attributes
    ----------
    region : int
        Contact code at the end.
    status : int
        ``OK``, ``DIVERGED`` or ``TOO_MANY_SWITCHES``.
    samples : numpy.ndarray
        (periods·N, nx) state at every step start t = (n0 + i)·h.
    poincare : numpy.ndarray
        (periods, nx) state at every period end.
    onsets_drive : numpy.ndarray
        Entries into drive-flank contact, per mesh.
    onsets_back : numpy.ndarray
        Entries into back-flank contact, per mesh.
    dte_min_m, dte_max_m : numpy.ndarray
        Exact extremes of δ_j over the window (m).
    visited : numpy.ndarray
        (M, 3) bool: BACK, FREE, DRIVE visited.
    touched : numpy.ndarray
        (periods·N, 2, M) bool: per step and mesh, the back (``[:, 0]``) and drive (``[:, 1]``)
        flank touched: in contact at the step end, or a contact entered during the step (so a
        contact shorter than a step counts, where a sample would miss it).
    """

    region: int
    status: int
    samples: np.ndarray    # (periods·N, nx) state at every step start t = (n0 + i)·h
    poincare: np.ndarray   # (periods, nx) state at every period end
    onsets_drive: np.ndarray   # entries into drive-flank contact, per mesh
    onsets_back: np.ndarray    # entries into back-flank contact
    dte_min_m: np.ndarray      # exact extremes of δ_j over the window
    dte_max_m: np.ndarray
    visited: np.ndarray    # (M, 3) bool: BACK, FREE, DRIVE visited
    touched: np.ndarray | None = None  # (periods·N, 2, M) bool: back, drive flank touched in each step


def samples_per_T0_for(system, samples_per_period: int) -> int:
    """Samples per fundamental period T0: ``samples_per_period`` per period of the fastest mesh, but ≥ 16 per
    period of the fastest mode and of the fastest transmission-error harmonic, and ≥ SMOOTH_SAMPLES
    per period of a mesh with a smooth stiffness wave.

    The grazing screen in the loop assumes a step that is short against every natural period
    (at most one extremum of δ per step), not only against the mesh period.  With smooth waves
    (Magnus' error falls as h⁴) also ≥ 64 per period of the fastest mode and ≥ 64 per period of a
    mesh's highest ``km_harmonics`` order, and N a multiple of the gcd of the smooth meshes'
    periods in T0.

    Parameters
    ----------
    system : GearPair, Train or System
        The case.
    samples_per_period : int
        Samples per period of the fastest mesh (:attr:`SolverOptions.samples_per_period`).

    Returns
    -------
    int
        N, the steps per T0 (the step is h = T0/N).
    """
    s = model.as_system(system)
    f_fast = float(s.natural_frequencies_hz.max())
    f0 = s.omega0 / (2 * math.pi)
    a = s.mesh_arrays
    # and ≥ 16 per period of the fastest te_harmonics term, which may be faster than every mesh
    n = max(samples_per_period * int(a["p"].max()), math.ceil(16.0 * f_fast / f0), 16 * int(a["te_p"].max(initial=0)))
    smooth = [(m, p) for m, p in zip(s.train.meshes, a["p"].tolist()) if m.smooth]
    if smooth:  # Magnus' error falls as h⁴, the crossings' partial steps' as h²–h³ (docs/trains.md)
        n = max([n, math.ceil(SMOOTH_SAMPLES_PER_MODE * f_fast / f0)]
                + [p * max(SMOOTH_SAMPLES, SMOOTH_SAMPLES_PER_ORDER * max(o for o, _, _ in m.km_harmonics))
                   for m, p in smooth])
        g = math.gcd(*[p for _, p in smooth])   # a multiple of g: the smooth waves' joint phases repeat
        n = -(-n // g) * g                      # every n/g steps, and so does the system of a step
    return int(n)


# samples of a smooth stiffness wave (km_harmonics): per mesh period, per period of its highest
# harmonic and per period of the fastest mode.  The paper's pair with k_1 = 0.2, k_2 = 0.05 is then
# within 5e-9 of the DTE range of the reference with impacts, 5e-11 without (32 samples: 8e-8
# and 1.3e-8); a planetary stage whose modes are 9× faster than its mesh needs the third
SMOOTH_SAMPLES, SMOOTH_SAMPLES_PER_ORDER, SMOOTH_SAMPLES_PER_MODE = 128, 64, 64


# ---------------------------------------------------------------- the tables of one case

_CAPACITY = 4
SLOT_ARRAYS = ("mat", "vec", "lam", "modal", "modes", "hvec", "proj", "hproj", "mproj")  # one entry per system
# the tables of the visited systems may take this much memory: each distinct combination of contact
# states (and stiffness stages) the response visits is a system (tens to hundreds of kB each)
MAX_TABLE_BYTES = 4 * 2**30


class TooManySystems(ArithmeticError):
    """The response visits more systems (contact-state combinations) than the tables may hold."""


class Tables:
    """A system's case data and the linear systems built so far (``data`` is what the compiled
    loop reads; it is replaced when the systems outgrow their arrays).

    Use :func:`build_tables`, which also builds the all-in-contact system.

    Parameters
    ----------
    system : GearPair, Train or System
        The case.
    samples_per_T0 : int
        N, the sample steps per fundamental period T0 (:func:`samples_per_T0_for`).

    Attributes
    ----------
    system : System
        The case as a ``model.System``.
    N : int
        Steps per T0.
    h : float
        Step length T0/N (s).
    nx : int
        Size of the integrated state.
    M : int
        Number of meshes.
    data : Data
        The arrays the compiled loop reads.
    ramp : TorqueRamp or None
        The torque ramp the tables carry (:func:`torque_ramp`), else None.

    Raises
    ------
    InputError
        A smooth stiffness wave (km_harmonics) whose step phases number more systems than a
        64-bit key holds.

    References
    ----------
    The step exponential exp(A h) of every system: a degree-16 Taylor series with scaling and
    squaring (C. Moler, C. Van Loan, "Nineteen dubious ways to compute the exponential of a matrix,
    twenty-five years later", SIAM Rev. 45, 3-49, 2003), balanced between angles and rates and
    evaluated by M. S. Paterson, L. J. Stockmeyer, "On the number of nonscalar multiplications
    necessary to evaluate polynomials", SIAM J. Comput. 2, 60-66 (1973).
    """

    def __init__(self, system, samples_per_T0: int):
        s = model.as_system(system)
        self.system = s
        N = int(samples_per_T0)
        M, nx, H = s.n_meshes, s.nx, len(s.harmonics)
        self.N, self.h, self.nx, self.M = N, s.train.fundamental_period_s / N, nx, M
        self._keys = {}    # (stage code, contact code) -> slot: exact Python ints for any number of meshes
        self._hkeys = []   # per slot: its key in the compiled loop's hash table
        self._drifts = []  # per slot: a free flight whose particular solution drifts
        self.ramp = None   # a TorqueRamp (torque_ramp): every system built gets its ramp tables
        self.structure = s.structure
        self._errors0 = None
        harm, mesh, mesh_i, wave, err = _case_arrays(s, N)
        self._backlash = mesh[:M, BACKLASH].tolist()
        self._weights = mesh_i[:M, WEIGHT].tolist()
        self._stage_mult = stage_multiplier(M)
        self._need = np.zeros(2 * M + 1, dtype=np.int64)  # a system the loop needs: contact states, stage; scratch
        cap = _CAPACITY
        self.data = Data(
            N=N, h=self.h, omega0=s.omega0, contact_damping=int(s.contact_damping),
            n_angles=nx - (len(s.train.bodies) if s.kind != "free-sdof" else nx // 2),
            stage_mult=self._stage_mult,
            tabulated=int(len(wave) > 0), any_waved=int(mesh_i[:, WAVED].any() or mesh_i[:, RADIX].any()), ramped=0, harm=harm, mesh=mesh,
            mesh_i=mesh_i,
            cd=s.cd, cv=s.cv, wave=wave, err=err, hash=_empty_hash(4 * cap),
            mat=np.zeros((cap, 3, nx, nx)), vec=np.zeros((cap, 13, nx)), lam=np.zeros((cap, nx), dtype=np.complex128),
            modal=np.zeros((cap, 2, nx, nx), dtype=np.complex128),
            modes=np.zeros((cap, nx + M + 3), dtype=np.int64),
            hvec=np.zeros((cap, 2, H, nx), dtype=np.complex128), proj=np.zeros((cap, 6, M)),
            hproj=np.zeros((cap, 2, H, M), dtype=np.complex128), mproj=np.zeros((cap, 2, M, nx), dtype=np.complex128),
            torques=np.zeros((3, 0)))

    # ---- per-case facts the callers use

    @property
    def b(self) -> np.ndarray:
        """(M,) backlash b_j per mesh (m)."""
        return self.data.mesh[:self.M, BACKLASH]

    @property
    def cd(self) -> np.ndarray:
        """(M, nx) δ_j = cd_j·x − e_j."""
        return self.data.cd

    @property
    def cv(self) -> np.ndarray:
        """(M, nx) δ̇_j = cv_j·x − ė_j."""
        return self.data.cv

    def mesh_errors(self, n: int):
        """(e_j, ė_j) at step n, from the same integer phases as the loop.

        Parameters
        ----------
        n : int
            Global step (t = n·h); only n mod N matters.

        Returns
        -------
        e_m : numpy.ndarray
            (M,) transmission errors e_j (m).
        e_rate_m_s : numpy.ndarray
            (M,) ė_j (m/s).
        """
        k = int(n) % self.N
        d = self.data
        if d.tabulated:
            return d.err[k, :, 0], d.err[k, :, 1]
        if k == 0 and self._errors0 is not None:
            return self._errors0
        wave, err = np.empty((len(d.harm), 2)), np.empty((self.M, 2))
        _phases(d, k, wave, err)
        if k == 0:
            self._errors0 = err[:, 0], err[:, 1]
        return err[:, 0], err[:, 1]

    def sample_errors(self) -> np.ndarray:
        """(N, M, 2): e_j (m) and ė_j (m/s) at the samples k = 0..N−1 of a period."""
        d = self.data
        if d.tabulated:
            return d.err[:-1]
        out = np.empty((d.N, self.M, 2))
        for k in range(d.N):
            out[k, :, 0], out[k, :, 1] = self.mesh_errors(k)
        return out

    def code_at(self, x, n: int = 0) -> int:
        """The contact code of the state x at step n.

        Parameters
        ----------
        x : array_like
            (nx,) state.
        n : int
            Global step (its phase n mod N).

        Returns
        -------
        int
            Σ_j state_j·3^j (BACK, FREE, DRIVE of :mod:`gearstudy.gearbox.model`).
        """
        e, _ = self.mesh_errors(n)
        code, power = 0, 1
        for delta, b in zip((self.data.cd @ np.asarray(x, dtype=float) - e).tolist(), self._backlash):
            code += power * (DRIVE if delta > b else (BACK if delta < -b else FREE))
            power *= 3
        return code

    def system_rates(self) -> np.ndarray:
        """|Re λ| of every system built so far (decay rates, 1/s)."""
        return np.abs(self.data.lam[:len(self._keys)].real).ravel()

    def states_of(self, code: int) -> np.ndarray:
        """The contact states (BACK, FREE, DRIVE per mesh, int64) of a contact code Σ_j state_j·3^j."""
        out, c = np.empty(self.M, dtype=np.int64), int(code)
        for j in range(self.M):
            c, out[j] = divmod(c, 3)
        return out

    def code_of(self, states) -> int:
        """The contact code Σ_j state_j·3^j of per-mesh contact states (a Python int: any M)."""
        code = 0
        for state in reversed(np.asarray(states[:self.M]).tolist()):
            code = 3 * code + state
        return code

    def hash_key(self, states, stage: int) -> int:
        """The key of a system in the compiled loop's hash table: (stage·stage_mult + Σ_j state_j·W_j)
        mod 2^64, masked to 62 bits, as the loop computes it in wrapping int64 arithmetic."""
        total = int(stage) * self._stage_mult + sum(int(w) * int(v) for w, v in zip(self._weights, states))
        return total % 2**64 & KEY_MASK

    def slot(self, code: int, stage: int = 0) -> int:
        """The slot of a system, built if needed.

        Parameters
        ----------
        code : int
            Contact code.
        stage : int
            Stiffness-stage code.

        Returns
        -------
        int
            Its index in the arrays of :attr:`data`.

        Raises
        ------
        ArithmeticError
            A system matrix with no modal form (eigenvalues not in conjugate pairs, or an undamped
            flight's zero eigenvalues that do not separate from the others): the solver reports it as a
            failed case.
        """
        self.ensure(code, stage)
        return self._keys[(int(stage), int(code))]

    def particular_rest(self, code: int) -> tuple[np.ndarray, bool]:
        """(x_c, drifts): the constant particular solution of the first-stage system of a contact
        code (its rest state, unless a free flight drifts).

        Parameters
        ----------
        code : int
            Contact code.

        Returns
        -------
        x_c : numpy.ndarray
            (nx,) the constant particular solution (a copy).
        drifts : bool
            True for a free flight whose particular solution drifts (x_c + x_v·s).

        Raises
        ------
        ArithmeticError
            A system matrix with no modal form (eigenvalues not in conjugate pairs, or an undamped
            flight's zero eigenvalues that do not separate from the others): the solver reports it as a
            failed case.
        """
        slot = self.slot(code)
        return self.data.vec[slot, VEC_XC].copy(), self._drifts[slot]

    # ---- building systems

    def ensure(self, code: int, stage: int = 0) -> None:
        """Build the system of a contact code and a stiffness-stage code if it is not built yet.

        Parameters
        ----------
        code : int
            Contact code Σ_j state_j·3^j (any number of meshes).
        stage : int
            Stiffness-stage code (the rectangular waves' bits, the smooth waves' step place above).

        Raises
        ------
        ArithmeticError
            A system matrix with no modal form (eigenvalues not in conjugate pairs, or an undamped
            flight's zero eigenvalues that do not separate from the others): the solver reports it as a
            failed case.
        """
        if (int(stage), int(code)) not in self._keys:
            self._build(int(code), int(stage))

    def _build(self, code: int, stage: int) -> None:
        states = self.states_of(code)
        if self.data.mesh_i[:, RADIX].any():
            A, g, gh = self.magnus_system(code, stage)
            n_zero = n_flight = None  # a step's propagator's logarithm: no K and C of its own
        else:
            A, g, gh = model.assemble_region(states, stage, *self.structure)
            n_zero, n_flight = model.zero_eigenvalues(states, stage, self.structure, flights=True)
        lam, V, Vinv, zero, n_modes, mode, weight = modal_forms(A, n_zero, n_flight)
        slot = len(self._keys)
        if slot == self.data.mat.shape[0]:
            self._grow()
        d = self.data
        _fill_slot(slot, A, g, gh, lam, V, Vinv, zero, n_modes, mode, weight, d.h, d.omega0, d.harm, d.n_angles,
                   d.cd, d.cv, d.mesh, d.mesh_i, d.mat, d.vec, d.lam, d.modal, d.modes, d.hvec, d.proj, d.hproj, d.mproj)
        off = self.nx + 1  # the slot's contact states and stage, which every lookup compares
        d.modes[slot, off:off + self.M], d.modes[slot, off + self.M] = states, stage
        self._keys[(stage, code)] = slot
        self._hkeys.append(self.hash_key(states, stage))
        self._drifts.append(bool(d.vec[slot, VEC_XV].any() or d.vec[slot, VEC_GN0].any()))  # (a slow block: its zeros)
        _insert(d.hash, self._hkeys[-1], slot)
        if self.ramp is not None:
            self.ramp.add(self, slot)

    def magnus_system(self, code: int, stage: int):
        """(A, g, ĝ) of the system of a step whose stage code holds smooth stiffness waves: the
        constant system whose step exponential is the fourth-order Magnus propagator of that
        step's time-varying system (:func:`magnus4`, from the systems at its two Gauss nodes).

        Parameters
        ----------
        code : int
            Contact code.
        stage : int
            Stage code: the rectangular waves' bits, and the step's place in the smooth waves'
            joint period above them.

        Returns
        -------
        tuple
            (A, g, ĝ) as :func:`magnus4` returns them.
        """
        d, M, s = self.data, self.M, self.system
        bits, k = stage % 2 ** M, stage >> M
        smooth = [j for j in range(M) if d.mesh_i[j, RADIX]]
        systems = []
        for c in MAGNUS_NODES:
            factors = self.structure.factors.copy()
            for j in smooth:   # mesh phase (mesh periods) at the node: (p_j k mod N + p_j c)/N
                p = int(d.mesh_i[j, PERIODS])
                factors[j, :] = s.train.meshes[j].stiffness_factor(((p * k) % d.N + p * c) / d.N)
            systems.append(model.assemble_region(self.states_of(code), bits,
                                                 *self.structure._replace(factors=factors)))
        return magnus4(systems, d.harm * d.omega0, d.h)

    def _grow(self) -> None:
        d = self.data
        cap = 2 * d.mat.shape[0]
        per_slot = sum(getattr(d, name)[0].nbytes for name in SLOT_ARRAYS) + 4 * 16
        if cap * per_slot > MAX_TABLE_BYTES:
            raise TooManySystems(
                f"the response visits more than {len(self._keys)} combinations of contact states and stiffness "
                f"stages ({per_slot / 1024:.0f} kB each for {self.nx} states and {self.M} meshes: over "
                f"{MAX_TABLE_BYTES / 2**30:g} GiB): too many meshes rattle independently for tables of their "
                "combinations (docs/trains.md, the practical limit)")
        grown = {}
        for name in SLOT_ARRAYS:
            old = getattr(d, name)
            new = np.zeros((cap,) + old.shape[1:], dtype=old.dtype)
            new[:len(old)] = old
            grown[name] = new
        table = _empty_hash(4 * cap)
        for slot, key in enumerate(self._hkeys):
            _insert(table, key, slot)
        self.data = d._replace(hash=table, **grown)


MAGNUS_NODES = (0.5 - math.sqrt(3.0) / 6.0, 0.5 + math.sqrt(3.0) / 6.0)  # Gauss–Legendre, on [0, 1] of a step


def magnus4(systems, omega_h: np.ndarray, h: float):
    """(A, g, ĝ) of the constant system ẋ = A x + g + Re Σ_h ĝ_h e^{iω_h t} whose exponential over
    one step h is the fourth-order Magnus propagator of the step's time-varying system.

    The step's system is given at the two Gauss nodes, systems = ((A1, g1, ĝ1), (A2, g2, ĝ2)):
    Ω = h/2 (Â1 + Â2) + √3 h²/12 [Â2, Â1], Â the generator of the state augmented by 1 and by cos,
    sin of every harmonic.  The augmented rows of Â are the same at both nodes (0, and the
    rotations at ω_h), so the commutator has none and Ω/h is again such a system: exact
    propagation, particular solutions and crossings carry over.  Local error O(h⁵), global O(h⁴).

    Parameters
    ----------
    systems : tuple
        ((A1, g1, ĝ1), (A2, g2, ĝ2)): A (nx, nx) in 1/s, g (nx,), ĝ (H, nx) complex, at the
        nodes t = (1/2 ∓ √3/6)·h of the step.
    omega_h : numpy.ndarray
        (H,) angular frequencies of the harmonics (rad/s).
    h : float
        Step length (s).

    Returns
    -------
    A : numpy.ndarray
        (nx, nx) the constant system matrix.
    g : numpy.ndarray
        (nx,) its constant forcing.
    g_hat : numpy.ndarray
        (H, nx) its harmonic forcing (complex).

    References
    ----------
    A. Iserles, S. P. Nørsett, "On the solution of linear differential equations in Lie groups",
    Phil. Trans. R. Soc. A 357 (1999); S. Blanes, F. Casas, J. A. Oteo, J. Ros, "The Magnus
    expansion and some of its applications", Phys. Rep. 470 (2009).
    """
    (A1, g1, gh1), (A2, g2, gh2) = systems
    n, H = A1.shape[0], len(omega_h)

    def augmented(A, g, gh):
        Z = np.zeros((n + 1 + 2 * H, n + 1 + 2 * H))
        Z[:n, :n], Z[:n, n] = A, g
        Z[:n, n + 1::2], Z[:n, n + 2::2] = gh.real.T, -gh.imag.T   # Re(ĝ e^{iθ}) = Re ĝ cos θ − Im ĝ sin θ
        for hh, w in enumerate(omega_h):
            c = n + 1 + 2 * hh
            Z[c, c + 1], Z[c + 1, c] = -w, w    # (cos θ)' = −ω sin θ, (sin θ)' = ω cos θ
        return Z

    Z1, Z2 = augmented(A1, g1, gh1), augmented(A2, g2, gh2)
    Z = 0.5 * (Z1 + Z2) + (math.sqrt(3.0) / 12.0) * h * (Z2 @ Z1 - Z1 @ Z2)
    return (np.ascontiguousarray(Z[:n, :n]), np.ascontiguousarray(Z[:n, n]),
            np.ascontiguousarray((Z[:n, n + 1::2] - 1j * Z[:n, n + 2::2]).T))


def build_tables(system, samples_per_T0: int) -> Tables:
    """The tables of a GearPair, Train or System with the all-in-contact systems built.

    Parameters
    ----------
    system : GearPair, Train or System
        The case.
    samples_per_T0 : int
        N, the steps per fundamental period T0 (:func:`samples_per_T0_for`).

    Returns
    -------
    Tables
        The case's tables; other systems are built as the runs meet them.

    Raises
    ------
    InputError
        A smooth stiffness wave has more step systems than a 64-bit key holds.
    ArithmeticError
        The all-in-contact system has no modal form.
    """
    tab = Tables(system, samples_per_T0)
    tab.ensure(model.all_contact(tab.system))
    return tab


def key_weights(M: int) -> np.ndarray:
    """W_j of the system key: 3^j (the exact contact code) for up to EXACT_MESHES meshes, else fixed
    pseudo-random odd 62-bit numbers (splitmix64 of j), the same in every process."""
    if M <= EXACT_MESHES:
        return np.array([3**j for j in range(M)], dtype=np.int64)
    out = []
    for j in range(M):
        z = (j + 1) * 0x9E3779B97F4A7C15 % 2**64
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9 % 2**64
        z = (z ^ (z >> 27)) * 0x94D049BB133111EB % 2**64
        out.append(((z ^ (z >> 31)) & KEY_MASK) | 1)
    return np.array(out, dtype=np.int64)


def stage_multiplier(M: int) -> int:
    """The stage code's factor in the system key: 3^M up to EXACT_MESHES meshes (then the key is
    stage·3^M + contact code exactly, wrapping only beyond), else a fixed odd 62-bit number."""
    return 3**M if M <= EXACT_MESHES else 0x2545F4914F6CDD1D & KEY_MASK


def _empty_hash(cap: int) -> np.ndarray:
    table = np.zeros((2, cap), dtype=np.int64)
    table[0] = -1
    return table


@functools.lru_cache(maxsize=256)  # a case's phases, asked again by continuation and the figure stages
def _case_arrays(s, N):
    """(harm, mesh, mesh_i, wave, err) of Data for a System and N samples per period; wave and err
    hold every sample when N·(H + M) ≤ TABULATE_LIMIT, else they are empty."""
    a = s.mesh_arrays
    harm = s.harmonics
    tabulate = N * (len(harm) + s.n_meshes) <= TABULATE_LIMIT
    mesh, mesh_i, err = _case_core(N, tabulate, s.omega0, a["em"], a["er"], a["phi"], a["b"], a["switch"], a["p"],
                                   s.mesh_harmonic, a["waved"], a["amplitude"], a["te_mesh"], a["te_amplitude"],
                                   a["te_phase"], a["te_p"], s.te_harmonic, a["lag"])
    # the smooth waves' stage digit is the step's place k mod L in the period L of their joint phases
    # (p_j k mod N for every smooth mesh j), above the rectangular waves' bits
    radix = np.zeros(len(mesh_i), dtype=np.int64)
    smooth = np.flatnonzero(a["smooth"])
    if len(smooth):
        L = N // math.gcd(N, *[int(a["p"][j]) for j in smooth])
        radix[smooth] = L
        if L * 2 ** s.n_meshes >= 2 ** 62:
            raise InputError(f"a smooth stiffness wave (km_harmonics) on a train of {s.n_meshes} meshes with {L} "
                             "distinct step phases: their stage code (the step's place k mod L above one bit per mesh) "
                             "does not fit 62 bits: a shorter fundamental period, or km_var (the rectangular wave)")
    if s.n_meshes > MAX_WAVED_MESHES and (a["waved"].any() or len(smooth)):
        raise InputError(f"stiffness waves (km_var, km_harmonics) on a train of {s.n_meshes} meshes: allowed on at "
                         f"most {MAX_WAVED_MESHES} meshes (their stages are bits of a 64-bit code)")
    mesh_i = np.ascontiguousarray(np.column_stack([mesh_i, radix]))
    mesh_i[:s.n_meshes, WEIGHT] = key_weights(s.n_meshes)
    if tabulate:
        wave = _harmonic_table(N, tuple(harm))
    else:  # read-only like the tabulated one: one array type in Data, one compiled loop
        wave = np.zeros((0, len(harm), 2))
        wave.flags.writeable = False
    return harm, mesh, mesh_i, wave, err


@njit(cache=True, error_model="numpy")
def _case_core(N, tabulate, omega0, em, er, phi, b, switch, p, harmonic, waved, amplitude, te_mesh, te_amplitude,
               te_phase, te_p, te_harmonic, lag):
    M = em.shape[0]
    K = te_mesh.shape[0]
    mesh = np.zeros((M + K, 10))
    mesh_i = np.zeros((M + K, 5), dtype=np.int64)
    err = np.empty((N + 1 if tabulate else 0, M, 2))
    for j in range(M):
        w = p[j] * omega0
        mesh[j, EM], mesh[j, ER], mesh[j, PHI], mesh[j, BACKLASH], mesh[j, SWITCH], mesh[j, OMEGA] = (
            em[j], er[j], phi[j], b[j], switch[j], w)
        mesh[j, AMPLITUDE], mesh[j, LAG] = amplitude[j], lag[j] * N   # the lag in units of 1/N period
        mesh[j, COS_PHI], mesh[j, SIN_PHI] = math.cos(phi[j]), math.sin(phi[j])  # once, not per δ evaluated
        mesh_i[j, HARMONIC], mesh_i[j, PERIODS], mesh_i[j, WAVED] = harmonic[j], p[j], waved[j]
        mesh_i[j, OWNER] = j
        if tabulate:
            for k in range(N + 1):
                a = 2.0 * math.pi * ((p[j] * k) % N) / N + phi[j]
                err[k, j, 0] = em[j] + er[j] * math.sin(a)
                err[k, j, 1] = er[j] * w * math.cos(a)
    for t in range(K):  # the te_harmonics terms, after the meshes' own rows
        r, j = M + t, te_mesh[t]
        mesh[r, ER], mesh[r, PHI], mesh[r, OMEGA] = te_amplitude[t], te_phase[t], te_p[t] * omega0
        mesh[r, COS_PHI], mesh[r, SIN_PHI] = math.cos(te_phase[t]), math.sin(te_phase[t])
        mesh_i[r, HARMONIC], mesh_i[r, PERIODS], mesh_i[r, OWNER] = te_harmonic[t], te_p[t], j
        if tabulate:
            for k in range(N + 1):
                a = 2.0 * math.pi * ((te_p[t] * k) % N) / N + te_phase[t]
                err[k, j, 0] += te_amplitude[t] * math.sin(a)
                err[k, j, 1] += te_amplitude[t] * mesh[r, OMEGA] * math.cos(a)
    return mesh, mesh_i, err


@functools.lru_cache(maxsize=64)
def _sample_angles(N, periods):
    """2π (p k mod N)/N for k = 0..N (exact integer phases), one column per p."""
    k = np.arange(N + 1, dtype=np.int64)
    return 2.0 * math.pi * (np.multiply.outer(k, np.array(periods, dtype=np.int64)) % N) / N


@functools.lru_cache(maxsize=64)
def _harmonic_table(N, harm):
    ang = _sample_angles(N, harm)
    table = np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    table.flags.writeable = False  # shared across cases
    return table


@njit(cache=True, error_model="numpy")
def _insert(table, key, slot):
    cap = table.shape[1]
    i = key % cap
    while table[0, i] >= 0:
        i = (i + 1) % cap
    table[0, i] = key
    table[1, i] = slot


@_compiled_only
def _find(d, key, state, stage):
    """The slot of the system with these contact states and stage code, or -1: open addressing on the
    key, every match checked against the slot's stored states and stage (a hash collision probes on)."""
    table = d.hash
    cap = table.shape[1]
    M = state.shape[0]
    off = d.modes.shape[1] - M - 2
    i = key % cap
    while True:
        k = table[0, i]
        if k < 0:
            return -1
        if k == key:
            slot = table[1, i]
            same = d.modes[slot, off + M] == stage
            j = 0
            while same and j < M:
                same = d.modes[slot, off + j] == state[j]
                j += 1
            if same:
                return slot
        i = (i + 1) % cap


@njit(cache=True, error_model="numpy", inline="always")
def _contact_key(d, state):
    """Σ_j state_j·W_j in wrapping int64 arithmetic (the exact contact code up to EXACT_MESHES meshes)."""
    code = np.int64(0)
    for j in range(state.shape[0]):
        code += state[j] * d.mesh_i[j, WEIGHT]
    return code


@njit(cache=True, error_model="numpy", inline="always")
def _system_key(d, code, stage):
    return (stage * d.stage_mult + code) & KEY_MASK


@functools.lru_cache(maxsize=256)  # a grid or sweep shares A across backlash and speed values
def _modal_forms_cached(shape, A_bytes, n_zero, n_flight):
    return _modal_forms(np.frombuffer(A_bytes).reshape(shape), n_zero, n_flight)


def modal_forms(A, n_zero=None, n_flight=None):
    """Modal form of a system matrix A: (lam, V, Vinv, zero, n_modes, mode, weight).

    zero: 1 at the zero eigenvalues of damped free flights (semisimple), 2 at the members of the slow
    block (an undamped flight, or modes slower than SLOW_RATIO·max|λ|: :func:`_slow_block_size`), 0
    elsewhere.  mode: one representative eigenvalue index per real eigenvalue or conjugate
    pair, weight 1 or 2.  Depends on A alone (not on backlash, speed or the forcing), so it is
    computed once per distinct A; the arrays are shared and must not be modified.

    Parameters
    ----------
    A : numpy.ndarray
        (nx, nx) real system matrix (1/s).
    n_zero : int, optional
        How many zero eigenvalues A has (:func:`gearstudy.gearbox.model.zero_eigenvalues`, from K and
        C); left out, those of modulus below ``ZERO_CLUSTER``·max|λ| (several) or 1e-10·max|λ| (one).
    n_flight : int, optional
        How many of them are undamped flights (Jordan blocks), from K and C as well; left out, decided
        by the rank of the balanced matrix (a badly scaled train, rotor 3.9e7 kg·m² beside a pinion of
        9, can put a damped zero's null vector below any rank threshold: counted, it need not be
        guessed).

    Returns
    -------
    tuple
        ``lam`` (nx,) eigenvalues (complex; a free flight's exactly 0), ``V``, ``Vinv`` (nx, nx)
        eigenvectors and their inverse, ``zero`` (nx,) int, ``n_modes`` int, ``mode`` (nx,) int,
        ``weight`` (nx,) float; read-only.

    Raises
    ------
    ArithmeticError
        A repeated zero eigenvalue that is not semisimple (no modal form), or eigenvalues not in
        conjugate pairs.
    """
    return _modal_forms_cached(A.shape, np.ascontiguousarray(A, dtype=float).tobytes(),
                               None if n_zero is None else int(n_zero), None if n_flight is None else int(n_flight))


def _modal_forms(A, n_zero=None, n_flight=None):
    """The eigen-decomposition by numpy (LAPACK), outside the compiled code: numba's linear
    algebra would cost seconds of compilation at every cold start, and this runs once per A."""
    try:
        return _modal_forms_of(A, *np.linalg.eig(A.astype(np.complex128)), n_zero, n_flight)
    except ArithmeticError as exc:
        if "conjugate pairs" not in str(exc):
            raise
    # repeated eigenvalues (the modes of identical planets): the complex solver can split a
    # degenerate pair unevenly; the real one returns exact conjugate pairs
    w, v = np.linalg.eig(A)
    return _modal_forms_of(A, w.astype(np.complex128), v.astype(np.complex128), n_zero, n_flight)


IMAG_NOISE = 1e-13   # |Im λ| below this × max|λ| is rounding: the eigenvalue is real
PARTICULAR_REFINEMENTS = 2  # sweeps of iterative refinement of a drifting particular solution
ZERO_CLUSTER = 1e-6  # |λ| below this × max|λ|, if several: the zero eigenvalue of free flights
SLOW_RATIO = 1e-4    # |λ| below this × max|λ| (beside zeros): a mode too slow for a particular solution
SLOW_GAP = 10.0      # the slow block ends where the next |λ| is at least this many times larger
BLOCK_TERMS = 12     # degree of the slow block's series exp(A_N s) (‖A_N‖ h ≤ BLOCK_NORM_STEP)
BLOCK_NORM_STEP = 0.2  # (0.2)^13/13! ≈ 1e-18: the series is exact to rounding over a step


def _modal_forms_of(A, w, v, n_zero=None, n_flight=None):
    n = A.shape[0]
    # a real eigenvalue's rounding noise in the imaginary part scales with the matrix (|A|·eps), not
    # with the eigenvalue: a slow real mode of a stiff train came out as −0.0399 − 1.2e-13j and, taken
    # for half of a conjugate pair, was dropped from the modal form
    w = np.where(np.abs(w.imag) <= 1e-12 * np.abs(w) + IMAG_NOISE * np.abs(w).max(), w.real + 0j, w)
    zero = np.zeros(n, dtype=np.int64)  # 1 at the zero eigenvalues of damped free flights, 2: undamped ones
    if n_zero is not None:  # counted from K and C: the n_zero eigenvalues nearest 0
        cluster = small = np.argsort(np.abs(w), kind="stable")[:n_zero]
    else:
        small = np.flatnonzero(np.abs(w) <= 1e-10 * np.abs(w).max())
        # a defective zero (a flight's angle and rate) comes out of eig split by about √eps·|A|: the
        # cluster of several zeros is taken wider than a single one
        cluster = np.flatnonzero(np.abs(w) <= ZERO_CLUSTER * np.abs(w).max())
    d_slow = _slow_block_size(w, len(cluster) if len(cluster) > 1 else len(small))
    if len(cluster) > 1:
        small = cluster
        # several free flights at once (planets with both meshes open): a modal form exists if the
        # zero eigenvalue is semisimple (its null space has the full multiplicity; each flight damped).
        # The rank is decided on the balanced matrix D⁻¹ A D: A mixes metres and radians per second,
        # and its unbalanced singular values put a slow rate mode (0.07 of 1.2e9) below any threshold
        from scipy.linalg import matrix_balance

        scale = matrix_balance(A, permute=False, separate=True)[1][0]
        B = A / scale[:, None] * scale[None, :]
        _, sv, Vt = np.linalg.svd(B)
        defective = (int(np.sum(sv <= 1e-10 * sv.max())) < len(small)) if n_flight is None else n_flight > 0
        if defective or d_slow > len(small):  # an undamped flight (a Jordan block), or a slow mode beside
            return _representatives(*_block_form(A, w, max(d_slow, len(small)), len(small)))
        v = v.copy()
        v[:, small] = scale[:, None] * Vt[-len(small):].T.conj()  # a basis of the null space
    elif d_slow > len(small):  # a slow mode (beside a free angle, or alone)
        return _representatives(*_block_form(A, w, d_slow, len(small)))
    Vinv = np.linalg.inv(v)
    zero[small] = 1
    w[small] = 0.0
    return _representatives(w, v, Vinv, zero)


def _slow_block_size(w, n_zero):
    """How many eigenvalues (the n_zero zeros first) form the slow block: those below SLOW_RATIO·max|λ|,
    if the next is SLOW_GAP times larger (else up to the first such gap below 1e-2·max|λ|); n_zero if
    there is no zero, no slow mode or no gap.  A mode that slow cannot carry a particular solution: x_p's
    −(W_j g)/λ_j and the homogeneous part cancel to 1/(|λ| h) of the step's motion (λ = 0.21 1/s
    beside 8.5e3 lost five digits of δ̇ and made a loose planet chatter), so its motion is a series
    in s instead, forced exactly."""
    size = np.sort(np.abs(w))
    n, top = len(size), size[-1] if len(size) else 0.0
    d = max(n_zero, int(np.sum(size <= SLOW_RATIO * top)))
    if d == n_zero or n_zero == 0:  # no slow mode beside the zeros (alone, a slow mode keeps its modal form)
        return n_zero
    while d < n and size[d] < 1e-2 * top:
        if d > 0 and size[d] >= SLOW_GAP * size[d - 1]:
            break
        d += 1
    if d <= n_zero or d >= n or size[d] < SLOW_GAP * size[d - 1]:
        return n_zero
    return d


def _block_form(A, w, d_slow, n_zero):
    """The slow block split off on A and on its balanced matrix B = D⁻¹ A D, the better kept: the
    smaller invariance residual |A U_N − U_N A_N| (as B sees it) plus |V V⁻¹ − I|.  Balancing can
    couple a slow damped rate to a flight (cond V 2.5e8 against 3.3e5 on A) or save a split A
    cannot make; A's own split can leave a residual of 1e-6 against 1e-9 on B (a loose planet beside
    a slow rate), and that residual acts as a force on the block.  The block's eigenvalues are eig's
    (its n_zero smallest exactly 0): the decay rates the solver reads (transients, tolerances)."""
    from scipy.linalg import matrix_balance

    n = A.shape[0]
    scale = matrix_balance(A, permute=False, separate=True)[1][0]
    B = A / scale[:, None] * scale[None, :]
    forms = []
    for form in (_flight_form(A, w, d_slow), _scaled(_flight_form(B, w, d_slow), scale)):
        _, V, Vinv, _ = form
        U, W = V[:, :d_slow].real, Vinv[:d_slow].real
        R = (A @ U - U @ (W @ A @ U)) / scale[:, None]
        bad = np.abs(R).max() / (np.abs(B).max() * np.abs(U / scale[:, None]).max())
        forms.append((bad + np.abs(V @ Vinv - np.eye(n)).max(), form))
    lam, V, Vinv, zero = min(forms, key=lambda f: f[0])[1]
    lam = lam.copy()
    lam[:d_slow] = w[np.argsort(np.abs(w), kind="stable")[:d_slow]]
    lam[:n_zero] = 0.0
    return lam, V, Vinv, zero


def _scaled(form, scale):
    """A modal form of D⁻¹ A D as one of A (D = diag(scale))."""
    lam, V, Vinv, zero = form
    return lam, scale[:, None] * V, Vinv / scale[None, :], zero


def _flight_form(A, w, d_zero):
    """The modal form of a system with a slow block: an undamped free flight (a loose gear, an idler
    or a planet with its meshes open and no damping on its motion: the zero eigenvalue is defective),
    or modes too slow for a particular solution beside it.

    The invariant subspace of the d_zero smallest eigenvalues is split off by an ordered real Schur
    form and a Sylvester equation (A Z = Z T, T = [[T11, T12], [0, T22]]; T11 X − X T22 = −T12
    block-diagonalises it): A [U_N, U_R] = [U_N, U_R] diag(A_N, A_R). The rest is modal as usual; on
    the block x = U_N c with ċ = A_N c + W_N g, whose members (``zero`` 2, weight −1) carry the series
    of exp(A_N s) and its forced response in s (the kernel's ``_modal_coeffs``, ``_block_forced``;
    ‖A_N‖ h is small, so BLOCK_TERMS terms are exact to rounding) instead of an exponential and a
    particular solution (Golub & Van Loan, Matrix Computations, 4th ed., 7.6: the block
    diagonalisation of a Schur form)."""
    from scipy.linalg import schur, solve_sylvester

    n = A.shape[0]
    size = np.sort(np.abs(w))
    # between the cluster and the rest (as eig sees them; Schur's are A's own, balanced or not)
    tol = math.sqrt(size[d_zero - 1] * size[d_zero]) if size[d_zero - 1] > 0 else 0.5 * size[d_zero]
    T, Z, d = schur(A, output="real", sort=lambda re, im: math.hypot(re, im) <= tol)
    if d != d_zero:
        raise ArithmeticError("an undamped free flight whose zero eigenvalues do not separate from the others")
    X = solve_sylvester(T[:d, :d], -T[d:, d:], -T[:d, d:])
    U_N, U_R = Z[:, :d], Z[:, :d] @ X + Z[:, d:]
    W_N, W_R = Z[:, :d].T - X @ Z[:, d:].T, Z[:, d:].T
    w_R, v_R = np.linalg.eig(T[d:, d:].astype(np.complex128))
    w_R = np.where(np.abs(w_R.imag) <= 1e-12 * np.abs(w_R) + IMAG_NOISE * np.abs(w).max(), w_R.real + 0j, w_R)
    V = np.concatenate([U_N.astype(np.complex128), U_R @ v_R], axis=1)
    Vinv = np.concatenate([W_N.astype(np.complex128), np.linalg.solve(v_R, W_R)], axis=0)
    lam = np.concatenate([np.zeros(d, dtype=np.complex128), w_R])
    zero = np.zeros(n, dtype=np.int64)
    zero[:d] = 2
    return lam, V, Vinv, zero


def _representatives(w, v, Vinv, zero):
    """(w, v, Vinv, zero, n_modes, mode, weight): one representative per real eigenvalue (weight 1)
    or conjugate pair (weight 2); a member of an undamped flight's block is its own (weight −1)."""
    n = len(w)
    # one representative per real eigenvalue (weight 1) or conjugate pair (weight 2)
    mode = np.zeros(n, dtype=np.int64)
    weight = np.zeros(n)
    m = 0
    for j in range(n):
        if zero[j] == 2:
            mode[m], weight[m] = j, -1.0
            m += 1
        elif w[j].imag == 0.0:
            mode[m], weight[m] = j, 1.0
            m += 1
        elif w[j].imag > 0.0:
            partner = np.abs(w - np.conj(w[j])) <= 1e-9 * abs(w[j])
            partner[j] = False
            if not partner.any():
                raise ArithmeticError("eigenvalues of a real system matrix are not in conjugate pairs")
            mode[m], weight[m] = j, 2.0
            m += 1
    if np.abs(weight).sum() != n:  # every eigenvalue once: a real one, or one of a conjugate pair
        raise ArithmeticError("eigenvalues of a real system matrix are not in conjugate pairs")
    for a in (w, v, Vinv, zero, mode, weight):
        a.flags.writeable = False  # shared by every system with this A
    return w, v, Vinv, zero, m, mode, weight


@_compiled_only
def _solve(A, b, x):
    """x ← A⁻¹ b by Gaussian elimination with partial pivoting (small systems; written out, so
    the kernel compiles without numba's linear algebra).  False if A is singular."""
    n = A.shape[0]
    M = A.copy()
    for i in range(n):
        x[i] = b[i]
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(M[r, c]) > abs(M[p, c]):
                p = r
        if M[p, c] == 0.0:
            return False
        if p != c:
            for q in range(n):
                M[c, q], M[p, q] = M[p, q], M[c, q]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, n):
            f = M[r, c] / M[c, c]
            if f != 0.0:
                for q in range(c, n):
                    M[r, q] -= f * M[c, q]
                x[r] -= f * x[c]
    for c in range(n - 1, -1, -1):
        acc = x[c]
        for q in range(c + 1, n):
            acc -= M[c, q] * x[q]
        x[c] = acc / M[c, c]
    return True


@njit(cache=True, error_model="numpy", inline="always")
def _expm_balanced(A, balance):
    """exp(A) of a small matrix: balanced by the diagonal similarity `balance` (angles and rates
    differ in scale by ~ω), Taylor series of degree 16 on B/2^s with ‖B/2^s‖₁ ≤ 1/2 (truncation
    < 1e-18 relative), then s squarings.  As accurate as scipy's expm (checked against 40-digit
    arithmetic) at a fraction of its cost at this size.  The series is evaluated by Paterson and
    Stockmeyer (SIAM J. Comput. 2, 1973): Horner in B⁴ over cubics in B, 7 products instead of 16
    (the products are most of a system's build)."""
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
    scale = 2.0**-s
    for i in range(n):
        for j in range(n):
            B[i, j] *= scale
    B2 = np.empty((n, n))
    B3 = np.empty((n, n))
    B4 = np.empty((n, n))
    _product(B, B, B2)
    _product(B2, B, B3)
    _product(B2, B2, B4)
    inv_fact = np.empty(17)
    inv_fact[0] = 1.0
    for j in range(1, 17):
        inv_fact[j] = inv_fact[j - 1] / j
    result = np.zeros((n, n))  # the top group: B⁴·(c16 I), folded into the first Horner step
    for i in range(n):
        result[i, i] = inv_fact[16]
    tmp = np.empty((n, n))
    for g in range(3, -1, -1):  # result ← result·B⁴ + c_4g I + c_4g+1 B + c_4g+2 B² + c_4g+3 B³
        _product(result, B4, tmp)
        c0, c1, c2, c3 = inv_fact[4 * g], inv_fact[4 * g + 1], inv_fact[4 * g + 2], inv_fact[4 * g + 3]
        for i in range(n):
            for j in range(n):
                result[i, j] = tmp[i, j] + c1 * B[i, j] + c2 * B2[i, j] + c3 * B3[i, j]
            result[i, i] += c0
    square = np.empty((n, n))
    for _ in range(s):
        _copy2(result, square)
        _matmul_into(square, result, tmp)  # result ← result²
    for i in range(n):
        for j in range(n):
            result[i, j] *= balance[i] / balance[j]
    return result


@_compiled_only
def _block_size(d, slot):
    """How many members the slow block of the system in ``slot`` has (they come first)."""
    m = 0
    while m < d.modes[slot, 0] and d.vec[slot, VEC_WEIGHT, m] < 0.0:
        m += 1
    return m


@njit(cache=True, error_model="numpy")
def _block_forced(AN, V, gn, gd, blk, h, out):
    """out += U_N (h φ1(A_N h) g_N + h² φ2(A_N h) ġ_N): the slow block's response over h to the forcing
    g_N + ġ_N s from rest (φ_k by their series to BLOCK_TERMS, Horner form)."""
    a1 = np.empty(blk)
    a2 = np.empty(blk)
    t1 = np.empty(blk)
    t2 = np.empty(blk)
    for m in range(blk):
        a1[m], a2[m] = gn[m], gd[m]
    for k in range(BLOCK_TERMS, 0, -1):
        for m in range(blk):
            acc1 = acc2 = 0.0
            for q in range(blk):
                acc1 += AN[m, q] * a1[q]
                acc2 += AN[m, q] * a2[q]
            t1[m], t2[m] = acc1, acc2
        for m in range(blk):
            a1[m] = gn[m] + h / (k + 1) * t1[m]
            a2[m] = gd[m] + h / (k + 2) * t2[m]
    for i in range(out.shape[0]):
        acc = 0.0
        for m in range(blk):
            acc += V[i, m].real * (h * a1[m] + 0.5 * h * h * a2[m])
        out[i] += acc


@njit(cache=True, error_model="numpy")
def _fill_slot(slot, A, g, gh, lam, V, Vinv, zero, n_modes, mode, weight, h, omega0, harm, n_angles, cd, cv, mesh,
               mesh_i, mat, vec, lams, modal, modes, hvec, proj, hproj, mproj):
    """Write one system into its slot: exp(A h), particular solutions, δ and δ̇ projections
    (compiled: this setup would otherwise cost more than a case's propagation)."""
    n = A.shape[0]
    M = cd.shape[0]
    H = harm.shape[0]
    # element loops, not slice assignments: each of those compiles a shape check with its message
    modes[slot, 0] = n_modes
    for i in range(n):
        vec[slot, VEC_G, i] = g[i]
        vec[slot, VEC_WEIGHT, i] = weight[i]
        lams[slot, i] = lam[i]
        modes[slot, 1 + i] = mode[i]
        for hh in range(H):
            hvec[slot, HV_G, hh, i] = gh[hh, i]
        for j in range(n):
            mat[slot, SYS_A, i, j] = A[i, j]
            modal[slot, MODAL_V, i, j] = V[i, j]
            modal[slot, MODAL_VINV, i, j] = Vinv[i, j]
    # similarity that balances angles against rates (rates scaled by the fastest frequency)
    w_ref = 1.0
    for i in range(n_angles, n):
        for j in range(n_angles):
            w_ref = max(w_ref, abs(A[i, j]))
    balance = np.ones(n)
    balance[n_angles:] = math.sqrt(w_ref)
    Ah = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            Ah[i, j] = A[i, j] * h
    Phi = _expm_balanced(Ah, balance)
    for i in range(n):
        for j in range(n):
            mat[slot, SYS_EXP, i, j] = Phi[i, j]
    xc = np.zeros(n)
    xv = np.zeros(n)
    blk = 0  # the slow block's members come first (zero 2)
    while blk < n and zero[blk] == 2:
        blk += 1
    if blk > 0:
        # the slow block carries its own forcing (its series in s); the particular solution is the
        # rest's: A x_c + (I − Π_N) g = 0, Π_N = U_N W_N, refined on its residual
        AU = np.zeros((n, blk))
        for i in range(n):
            for b in range(blk):
                acc = 0.0
                for q in range(n):
                    acc += A[i, q] * V[q, b].real
                AU[i, b] = acc
        for a in range(blk):
            for b in range(blk):
                acc = 0.0
                for i in range(n):
                    acc += Vinv[a, i].real * AU[i, b]
                mat[slot, SYS_AN, a, b] = acc
            gn = 0.0
            for i in range(n):
                gn += Vinv[a, i].real * g[i]
            vec[slot, VEC_GN, a] = gn
            vec[slot, VEC_GN0, a] = gn
            vec[slot, VEC_GD, a] = 0.0
        rhs = np.empty(n)
        for i in range(n):
            acc = g[i]
            for a in range(blk):
                acc -= V[i, a].real * vec[slot, VEC_GN, a]
            rhs[i] = acc
        for sweep in range(1 + PARTICULAR_REFINEMENTS):
            for j in range(blk, n):
                coef = 0j
                for i in range(n):
                    coef += Vinv[j, i] * rhs[i]
                for i in range(n):
                    xc[i] -= (V[i, j] * coef / lam[j]).real
            for i in range(n):
                acc = g[i]
                for a in range(blk):
                    acc -= V[i, a].real * vec[slot, VEC_GN, a]
                for q in range(n):
                    acc += A[i, q] * xc[q]
                rhs[i] = acc
        qh = np.zeros(n)
        _block_forced(mat[slot, SYS_AN], V, vec[slot, VEC_GN], vec[slot, VEC_GD], blk, h, qh)
        for i in range(n):
            vec[slot, VEC_QH, i] = qh[i]
    elif zero.sum() == 0:
        minus_g = np.empty(n)
        for i in range(n):
            minus_g[i] = -g[i]
        _solve(A, minus_g, xc)
    else:
        # constant forcing along the null directions drives a drift x_c + xv·s:
        # xv = Σ_{λ_j=0} V_j (Vinv_j·g), x_c = −Σ_{λ_j≠0} V_j (Vinv_j·g) / λ_j.
        # Then refined on its residual x_v − A x_c − g: a slow damped rate beside a free angle
        # (λ = −0.16 beside 0, |A| 2·10⁴) leaves the modal sums a residual of 3e-6 m/s on an open
        # mesh, and a residual is a force: the trajectory drifts by it every step
        rhs = np.empty(n)
        for i in range(n):
            rhs[i] = g[i]
        for sweep in range(1 + PARTICULAR_REFINEMENTS):
            for j in range(n):
                coef = 0j
                for i in range(n):
                    coef += Vinv[j, i] * rhs[i]
                for i in range(n):
                    if zero[j]:
                        xv[i] += (V[i, j] * coef).real
                    else:
                        xc[i] -= (V[i, j] * coef / lam[j]).real
            for i in range(n):  # the residual, solved for again
                acc = g[i] - xv[i]
                for q in range(n):
                    acc += A[i, q] * xc[q]
                rhs[i] = acc
    for i in range(n):
        vec[slot, VEC_XC, i] = xc[i]
        vec[slot, VEC_XV, i] = xv[i]
        vec[slot, VEC_P0, i] = xc[i]
        vec[slot, VEC_P1, i] = xv[i]
        vec[slot, VEC_P2, i] = 0.0
        vec[slot, VEC_XC0, i] = xc[i]
        vec[slot, VEC_XV0, i] = xv[i]
    shifted = np.empty((n, n), dtype=np.complex128)
    xh = np.empty(n, dtype=np.complex128)
    for hh in range(H):
        for i in range(n):
            for j in range(n):
                shifted[i, j] = -A[i, j]
            shifted[i, i] += 1j * (harm[hh] * omega0)
        for i in range(n):
            xh[i] = gh[hh, i]
        _solve(shifted, xh, xh)
        for i in range(n):
            hvec[slot, HV_X, hh, i] = xh[i]
    for j in range(M):
        dc = dv = vc = vv = 0.0
        for i in range(n):
            dc += cd[j, i] * xc[i]
            dv += cd[j, i] * xv[i]
            vc += cv[j, i] * xc[i]
            vv += cv[j, i] * xv[i]
        proj[slot, PR_DC, j], proj[slot, PR_DV, j], proj[slot, PR_VC, j], proj[slot, PR_VV, j] = dc, dv, vc, vv
        da = va = 0.0
        for i in range(n):
            da += cd[j, i] * vec[slot, VEC_P2, i]
            va += cv[j, i] * vec[slot, VEC_P2, i]
        proj[slot, PR_DA, j], proj[slot, PR_VA, j] = da, va
        for hh in range(H):
            dh = vh = 0j
            for i in range(n):
                dh += cd[j, i] * hvec[slot, HV_X, hh, i]
                vh += cv[j, i] * hvec[slot, HV_X, hh, i]
            hproj[slot, HP_D, hh, j], hproj[slot, HP_V, hh, j] = dh, vh
        for q in range(n):
            cdv = cvv = 0j
            for i in range(n):
                cdv += cd[j, i] * V[i, q]
                cvv += cv[j, i] * V[i, q]
            mproj[slot, MP_D, j, q], mproj[slot, MP_V, j, q] = cdv, cvv
    # the te_harmonics terms ride on their harmonic's projections, so that δ(s) needs no sum of its own:
    # −e_n sin(a + φ_n) = Re(i e_n e^{iφ_n} e^{ia}) in δ, −n ω e_n cos(a + φ_n) = Re(−n ω e_n e^{iφ_n} e^{ia}) in δ̇
    for r in range(M, mesh.shape[0]):
        j, hh = mesh_i[r, OWNER], mesh_i[r, HARMONIC]
        e_c = mesh[r, ER] * complex(math.cos(mesh[r, PHI]), math.sin(mesh[r, PHI]))
        hproj[slot, HP_D, hh, j] += 1j * e_c
        hproj[slot, HP_V, hh, j] -= mesh[r, OMEGA] * e_c


# ---------------------------------------------------------------- Python API

_NO_SAMPLES = np.zeros((0, 0))
NO_TANGENT = np.zeros((0, 0))


def _call(tab: Tables, x, n0, code, periods, Y, log_r, qr_every, record, steps=None):
    nx = len(x)
    nsteps = periods * tab.N if steps is None else int(steps)
    poincare = np.zeros((periods, nx))
    cum_log = np.zeros((periods, nx))
    samples = np.zeros((nsteps, nx + FLAG_COLUMNS * tab.M)) if record else np.zeros((0, nx))
    stats = np.zeros((tab.M, 7))
    stats[:, 2], stats[:, 3] = np.inf, -np.inf
    i = 0
    state = tab.states_of(code)
    while True:
        status, i = _run(tab.data, x, n0, state, nsteps, i, Y, log_r, qr_every, record, samples, poincare, cum_log,
                         stats, tab._need)
        if status != MISSING:
            return tab.code_of(state), status, poincare, cum_log, samples, stats
        tab.ensure(tab.code_of(tab._need), int(tab._need[tab.M]))


def propagate(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int) -> Flow:
    """Advance x (in place) by whole fundamental periods from global step n0 (t = n0·h).

    Parameters
    ----------
    tab : Tables
        The case's tables (systems met for the first time are built on the way).
    x : numpy.ndarray
        (nx,) float64 state at step n0, overwritten by the state at the end.
    n0 : int
        Global step of the start (its phase n0 mod N; a section point for whole periods).
    region : int
        Contact code of x at n0 (:meth:`Tables.code_at`).
    periods : int
        Fundamental periods T0 to advance (periods·N steps).

    Returns
    -------
    Flow
        ``region``, ``status`` and the ``poincare`` points at the period ends; a failure is a
        status (``DIVERGED``, ``TOO_MANY_SWITCHES``), not an exception.

    Raises
    ------
    ArithmeticError
        A system met on the way has no modal form (the solver: a failed case).
    """
    code, status, poincare, _, _, _ = _call(tab, x, n0, region, periods, NO_TANGENT, np.zeros(len(x)), 0, False)
    return Flow(code, status, poincare, NO_TANGENT, _NO_SAMPLES)


def monodromy(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int) -> Flow:
    """Advance x (in place) and return the Jacobian of the flow over `periods` fundamental
    periods (the monodromy matrix of a periodic orbit through x; saltation included).

    Parameters
    ----------
    tab : Tables
        The case's tables.
    x : numpy.ndarray
        (nx,) state at step n0, overwritten by the state at the end.
    n0 : int
        Global step of the start.
    region : int
        Contact code of x at n0.
    periods : int
        Fundamental periods to advance.

    Returns
    -------
    Flow
        As :func:`propagate`, with ``jacobian`` (nx, nx) = d x_end / d x_start.

    Raises
    ------
    ArithmeticError
        A system met on the way has no modal form (the solver: a failed case).
    """
    M = np.eye(len(x))
    code, status, poincare, _, _, _ = _call(tab, x, n0, region, periods, M, np.zeros(len(x)), 0, False)
    return Flow(code, status, poincare, M, _NO_SAMPLES)


def benettin(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int, Y: np.ndarray,
             log_r: np.ndarray, qr_every: int) -> Flow:
    """Advance x and the tangent basis Y (both in place), re-orthonormalising Y every
    qr_every steps and at each period end; log R_ii accumulate in log_r (in place).

    The QR (Benettin) method: :func:`~gearstudy.dynamics.lyapunov.qr_reorthonormalize` inside the
    compiled loop; the exponents are the slopes of ``cum_log`` in time
    (:func:`~gearstudy.dynamics.lyapunov.fit_exponents`).

    Parameters
    ----------
    tab : Tables
        The case's tables.
    x : numpy.ndarray
        (nx,) state at step n0, overwritten by the state at the end.
    n0 : int
        Global step of the start.
    region : int
        Contact code of x at n0.
    periods : int
        Fundamental periods to advance.
    Y : numpy.ndarray
        (nx, p) tangent basis, p ≤ nx, overwritten by Q.
    log_r : numpy.ndarray
        (nx,) running Σ log R_ii, added to in place (the first p entries).
    qr_every : int
        Steps between re-orthonormalisations (≥ 1; also at every period end; 0: none at all).

    Returns
    -------
    Flow
        As :func:`propagate`, with ``jacobian`` = Y and ``cum_log`` (periods, nx) the running sums
        at the period ends.

    Raises
    ------
    ArithmeticError
        A system met on the way has no modal form (the solver: a failed case).

    References
    ----------
    G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, Meccanica 15, 9-20 and 21-30 (1980).
    """
    code, status, poincare, cum_log, _, _ = _call(tab, x, n0, region, periods, Y, log_r, qr_every, False)
    return Flow(code, status, poincare, Y, cum_log)


def record_window(tab: Tables, x: np.ndarray, n0: int, region: int, periods: int, Y: np.ndarray = NO_TANGENT,
                  log_r: np.ndarray | None = None, qr_every: int = 0, steps: int | None = None) -> Window:
    """Advance x (in place) over a window, recording samples, exact extremes and contacts; with a
    tangent basis Y (nx × p) also advance it as :func:`benettin` does.  ``steps``: a window of that
    many steps instead (periods = 0: no Poincaré points).

    Parameters
    ----------
    tab : Tables
        The case's tables.
    x : numpy.ndarray
        (nx,) state at step n0, overwritten by the state at the end.
    n0 : int
        Global step of the start.
    region : int
        Contact code of x at n0.
    periods : int
        Fundamental periods in the window.
    Y : numpy.ndarray
        (nx, p) tangent basis, advanced in place; default none (``NO_TANGENT``).
    log_r : numpy.ndarray, optional
        (nx,) running Σ log R_ii, added to in place.
    qr_every : int
        Steps between re-orthonormalisations of Y (0: none).
    steps : int, optional
        The window's length in steps, instead of periods·N.

    Returns
    -------
    Window
        Samples at every step start, the Poincaré points, contact onsets, the exact δ extremes
        and the contact states visited per mesh.

    Raises
    ------
    ArithmeticError
        A system met on the way has no modal form (the solver: a failed case).
    """
    log_r = np.zeros(len(x)) if log_r is None else log_r
    nx, M = len(x), tab.M
    code, status, poincare, _, samples, stats = _call(tab, x, n0, region, periods, Y, log_r, qr_every, True, steps)
    touched = np.stack([samples[:, nx:nx + M] > 0.0, samples[:, nx + 2 * M:nx + 3 * M] > 0.0], axis=1)
    return Window(code, status, np.ascontiguousarray(samples[:, :nx]), poincare, stats[:, 0].astype(np.int64),
                  stats[:, 1].astype(np.int64), stats[:, 2].copy(), stats[:, 3].copy(), stats[:, 4:7] > 0, touched)


def joined(windows: list) -> Window:
    """One Window from consecutive ones (the last one's region and status).

    Parameters
    ----------
    windows : list of Window
        Consecutive windows, in order.

    Returns
    -------
    Window
        Samples and Poincaré points stacked, onsets summed, extremes and visited states combined.
    """
    if len(windows) == 1:
        return windows[0]
    return Window(windows[-1].region, windows[-1].status, np.vstack([w.samples for w in windows]),
                  np.vstack([w.poincare for w in windows]), sum(w.onsets_drive for w in windows),
                  sum(w.onsets_back for w in windows), np.min([w.dte_min_m for w in windows], axis=0),
                  np.max([w.dte_max_m for w in windows], axis=0), np.any([w.visited for w in windows], axis=0),
                  np.concatenate([w.touched for w in windows]))


def shoot(tab: Tables, x_guess: np.ndarray, k: int, scale: np.ndarray, tol_stop: float, tol_accept: float,
          max_iter: int):
    """Newton on P^k(x) = x on the section t ≡ 0 (mod T0), from x_guess: (x*, monodromy at x*,
    its eigenvalues) or None.  Stops at |P^k(x) − x|·scale ≤ tol_stop, or when rounding stalls it below tol_accept.

    The loop is Python around the compiled monodromy: compiled, it would embed a second copy of the
    whole propagation loop (5 s of a cold start) to save ~10 µs a Newton step.

    Parameters
    ----------
    tab : Tables
        The case's tables.
    x_guess : array_like
        (nx,) start of Newton, on the section.
    k : int
        The period, in fundamental periods T0.
    scale : numpy.ndarray
        (nx,) factors that turn a state difference into metres on the lines of action.
    tol_stop : float
        Converged at a residual max |P^k(x) − x|·scale ≤ tol_stop (m).
    tol_accept : float
        Also converged when the residual is ≤ tol_accept (m) and no longer halves (rounding).
    max_iter : int
        Newton iterations at most.

    Returns
    -------
    tuple or None
        (x*, M, μ): the orbit's section point (nx,), its monodromy matrix (nx, nx) and the
        multipliers (complex, unsorted); None if Newton does not converge, a propagation fails or
        I − M is singular (a multiplier at +1).
    """
    x = np.array(x_guess, dtype=float)
    dx = np.empty(len(x))
    last = np.inf
    for _ in range(max_iter):
        x_end = x.copy()
        code = region_code(tab.data, x, 0) if tab.M <= EXACT_MESHES else tab.code_at(x, 0)  # compiled: int64
        flow = monodromy(tab, x_end, 0, code, k)
        if flow.status != OK:
            return None
        outcome, last = newton_step(x, x_end, flow.jacobian, scale, tol_stop, tol_accept, last, dx)
        if outcome == _CONVERGED:
            return x, flow.jacobian, np.linalg.eigvals(flow.jacobian)
        if outcome == _FAILED:
            return None
    return None


_CONVERGED, _STEPPED, _FAILED = 0, 1, 2


@njit(cache=True, error_model="numpy")
def newton_step(x, x_end, M, scale, tol_stop, tol_accept, last, dx):
    """One Newton step on P^k(x) = x (compiled).

    Given x_end = P^k(x) and M = ∂P^k/∂x: (_CONVERGED, residual), or x ← x + (I − M)⁻¹(x_end − x)
    and (_STEPPED, residual), or (_FAILED, residual) for a multiplier at +1 or a non-finite step.

    Parameters
    ----------
    x : numpy.ndarray
        (nx,) current point, updated in place on a step.
    x_end : numpy.ndarray
        (nx,) P^k(x).
    M : numpy.ndarray
        (nx, nx) ∂P^k/∂x at x.
    scale : numpy.ndarray
        (nx,) factors to metres on the lines of action.
    tol_stop, tol_accept : float
        As :func:`shoot` (m).
    last : float
        The previous residual (m; inf at the first step).
    dx : numpy.ndarray
        (nx,) work array, the step.

    Returns
    -------
    outcome : int
        0 (converged), 1 (stepped) or 2 (failed).
    residual : float
        max |x_end − x|·scale before the step (m).
    """
    nx = x.shape[0]
    res = 0.0
    for a in range(nx):
        res = max(res, abs((x_end[a] - x[a]) * scale[a]))
    if res <= tol_stop or (res <= tol_accept and res >= 0.5 * last):
        return _CONVERGED, res
    rhs = np.empty(nx)
    J = np.empty((nx, nx))
    for a in range(nx):
        rhs[a] = x[a] - x_end[a]
        for c in range(nx):
            J[a, c] = M[a, c] - (1.0 if a == c else 0.0)
    if not _solve(J, rhs, dx):
        return _FAILED, res
    for a in range(nx):
        if not math.isfinite(dx[a]):
            return _FAILED, res
    for a in range(nx):
        x[a] += dx[a]
    return _STEPPED, res


# ---------------------------------------------------------------- compiled loop

@njit(cache=True, error_model="numpy", inline="always")
def _region(delta, b):
    if delta > b:
        return DRIVE
    if delta < -b:
        return BACK
    return FREE


@njit(cache=True, error_model="numpy", _nrt=False)  # borrowing (see _borrowing), and callable from Python
def _phases(d, k, wave, err):
    """cos, sin of the harmonic angles and e_j, ė_j at sample k: from the tables, or from the
    exact integer phase 2π (p k mod N)/N."""
    if d.tabulated:
        for hh in range(d.harm.shape[0]):
            wave[hh, 0], wave[hh, 1] = d.wave[k, hh, 0], d.wave[k, hh, 1]
        for j in range(d.cd.shape[0]):
            err[j, 0], err[j, 1] = d.err[k, j, 0], d.err[k, j, 1]
        return
    for hh in range(d.harm.shape[0]):
        a = 2.0 * math.pi * ((d.harm[hh] * k) % d.N) / d.N
        wave[hh, 0], wave[hh, 1] = math.cos(a), math.sin(a)
    for j in range(d.cd.shape[0]):
        a = 2.0 * math.pi * ((d.mesh_i[j, PERIODS] * k) % d.N) / d.N + d.mesh[j, PHI]
        err[j, 0] = d.mesh[j, EM] + d.mesh[j, ER] * math.sin(a)
        err[j, 1] = d.mesh[j, ER] * d.mesh[j, OMEGA] * math.cos(a)
    for r in range(d.cd.shape[0], d.mesh.shape[0]):  # te_harmonics terms
        j = d.mesh_i[r, OWNER]
        a = 2.0 * math.pi * ((d.mesh_i[r, PERIODS] * k) % d.N) / d.N + d.mesh[r, PHI]
        err[j, 0] += d.mesh[r, ER] * math.sin(a)
        err[j, 1] += d.mesh[r, ER] * d.mesh[r, OMEGA] * math.cos(a)


@njit(cache=True, error_model="numpy")
def region_code(d, x, k):
    """Contact code of state x at sample k (compiled; :meth:`Tables.code_at` from Python).

    Parameters
    ----------
    d : Data
        The tables' ``data``.
    x : numpy.ndarray
        (nx,) state.
    k : int
        Sample index in the period, 0 ≤ k ≤ N.

    Returns
    -------
    int
        Σ_j state_j·3^j.
    """
    wave = np.empty((d.harm.shape[0], 2))
    err = np.empty((d.cd.shape[0], 2))
    _phases(d, k, wave, err)
    code = 0
    power = 1
    for j in range(d.cd.shape[0]):  # the exact contact code for up to EXACT_MESHES meshes (shoot asks no more)
        delta = -err[j, 0]
        for a in range(x.shape[0]):
            delta += d.cd[j, a] * x[a]
        code += _region(delta, d.mesh[j, BACKLASH]) * power
        power *= 3
    return code


# Modal form: x(s) = x_p + Σ_m w_m Re(V[:, j_m] e^{λ_j s} z_j) over one representative j_m of
# each real eigenvalue (w = 1) or conjugate pair (w = 2): half the complex exponentials.

@_borrowing
def _modal_coeffs(d, slot, x, ang, z, y):
    """z_m ← (V⁻¹ (x − x_p))_j for the representative modes of the system in `slot`, x_p at the
    harmonic angles `ang` (s = 0 from the piece start)."""
    nx = x.shape[0]
    for i in range(nx):
        y[i] = x[i] - d.vec[slot, VEC_XC, i]
    for hh in range(d.harm.shape[0]):
        c, sn = math.cos(ang[hh]), math.sin(ang[hh])
        for i in range(nx):
            xh = d.hvec[slot, HV_X, hh, i]
            y[i] -= xh.real * c - xh.imag * sn
    for m in range(d.modes[slot, 0]):
        j = d.modes[slot, 1 + m]
        acc = 0j
        for i in range(nx):
            acc += d.modal[slot, MODAL_VINV, j, i] * y[i]
        z[m] = acc
    blk = _block_size(d, slot)
    # the slow block: c(s) = Σ_k c_k s^k with k c_k = A_N c_{k−1} + g_N [k = 1] + ġ_N [k = 2]
    # (ċ = A_N c + g_N + ġ_N s), c_k in z[k nx + m]
    for k in range(1, BLOCK_TERMS + 1 if blk else 0):
        for m in range(blk):
            acc = 0.0
            for q in range(blk):
                acc += d.mat[slot, SYS_AN, m, q] * z[(k - 1) * nx + q].real
            if k == 1:
                acc += d.vec[slot, VEC_GN, m]
            elif k == 2:
                acc += d.vec[slot, VEC_GD, m]
            z[k * nx + m] = acc / k
    for i in range(nx * (BLOCK_TERMS + 1), z.shape[0]):  # no offsets until _start_piece sets them
        z[i] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _series(z, m, s, nx):
    """c_m(s) = Σ_k c_k s^k of slow-block member m (coefficients in z[k nx + m])."""
    c = z[BLOCK_TERMS * nx + m].real
    for k in range(BLOCK_TERMS - 1, -1, -1):
        c = c * s + z[k * nx + m].real
    return c


@_borrowing
def _delta_at(d, slot, jm, z, ang, s):
    """(δ, δ̇) of mesh jm at offset s from a piece start with modal coefficients z and angles ang."""
    nx, M = d.cd.shape[1], d.cd.shape[0]
    dd = d.proj[slot, PR_DC, jm] + d.proj[slot, PR_DV, jm] * s + d.proj[slot, PR_DA, jm] * (s * s)
    vv = d.proj[slot, PR_VC, jm] + d.proj[slot, PR_VV, jm] * s + d.proj[slot, PR_VA, jm] * (s * s)
    for hh in range(d.harm.shape[0]):
        a = ang[hh] + d.harm[hh] * d.omega0 * s
        c, sn = math.cos(a), math.sin(a)
        dh, vh = d.hproj[slot, HP_D, hh, jm], d.hproj[slot, HP_V, hh, jm]
        dd += dh.real * c - dh.imag * sn
        vv += vh.real * c - vh.imag * sn
    w = d.mesh[jm, OMEGA]
    a = ang[d.mesh_i[jm, HARMONIC]] + w * s + d.mesh[jm, PHI]
    dd -= d.mesh[jm, EM] + d.mesh[jm, ER] * math.sin(a)
    vv -= d.mesh[jm, ER] * w * math.cos(a)
    for m in range(d.modes[slot, 0]):
        j = d.modes[slot, 1 + m]
        wm = d.vec[slot, VEC_WEIGHT, m]
        if wm < 0.0:  # a member of the slow block: its series in s
            c = _series(z, m, s, nx)
            dd += d.mproj[slot, MP_D, jm, j].real * c
            vv += d.mproj[slot, MP_V, jm, j].real * c
            continue
        # exp(0) z = z exactly: a piece start (_start_piece) needs no exponentials
        ez = z[m] if s == 0.0 else np.exp(d.lam[slot, j] * s) * z[m]
        dd += wm * (d.mproj[slot, MP_D, jm, j] * ez).real
        vv += wm * (d.mproj[slot, MP_V, jm, j] * ez).real
    zo = nx * (BLOCK_TERMS + 1)  # the piece's offsets (_start_piece)
    return dd + z[zo + nx + jm].real, vv + z[zo + nx + M + jm].real


@_borrowing
def _deltas_at(d, slot, z, ang, s, dout, vout):
    """(δ_j, δ̇_j) of every mesh at offset s (as _delta_at, the harmonics' and modes' exponentials
    computed once for all meshes)."""
    M = d.cd.shape[0]
    nx = d.cd.shape[1]
    H = d.harm.shape[0]
    for j in range(M):
        dout[j] = d.proj[slot, PR_DC, j] + d.proj[slot, PR_DV, j] * s + d.proj[slot, PR_DA, j] * (s * s)
        vout[j] = d.proj[slot, PR_VC, j] + d.proj[slot, PR_VV, j] * s + d.proj[slot, PR_VA, j] * (s * s)
    for hh in range(H):
        a = ang[hh] + d.harm[hh] * d.omega0 * s
        c, sn = math.cos(a), math.sin(a)
        for j in range(M):
            dh, vh = d.hproj[slot, HP_D, hh, j], d.hproj[slot, HP_V, hh, j]
            dout[j] += dh.real * c - dh.imag * sn
            vout[j] += vh.real * c - vh.imag * sn
            if d.mesh_i[j, HARMONIC] == hh:  # the mesh's own transmission error: sin(a + φ), cos(a + φ)
                cp, sp = d.mesh[j, COS_PHI], d.mesh[j, SIN_PHI]
                dout[j] -= d.mesh[j, EM] + d.mesh[j, ER] * (sn * cp + c * sp)
                vout[j] -= d.mesh[j, ER] * d.mesh[j, OMEGA] * (c * cp - sn * sp)
    for m in range(d.modes[slot, 0]):
        jm = d.modes[slot, 1 + m]
        wm = d.vec[slot, VEC_WEIGHT, m]
        if wm < 0.0:  # a member of the slow block: its series in s
            c = _series(z, m, s, nx)
            for j in range(M):
                dout[j] += d.mproj[slot, MP_D, j, jm].real * c
                vout[j] += d.mproj[slot, MP_V, j, jm].real * c
            continue
        ez = np.exp(d.lam[slot, jm] * s) * z[m]
        for j in range(M):
            dout[j] += wm * (d.mproj[slot, MP_D, j, jm] * ez).real
            vout[j] += wm * (d.mproj[slot, MP_V, j, jm] * ez).real
    zo = nx * (BLOCK_TERMS + 1)  # the piece's offsets (_start_piece)
    for j in range(M):
        dout[j] += z[zo + nx + j].real
        vout[j] += z[zo + nx + M + j].real


@_borrowing
def _modal_state(d, slot, z, ang, s, out):
    """out ← x(s) in the system of `slot` from the piece's modal coefficients z and angles ang."""
    nx = out.shape[0]
    for i in range(nx):
        out[i] = d.vec[slot, VEC_XC, i] + d.vec[slot, VEC_XV, i] * s + d.vec[slot, VEC_P2, i] * (s * s)
    for hh in range(d.harm.shape[0]):
        a = ang[hh] + d.harm[hh] * d.omega0 * s
        c, sn = math.cos(a), math.sin(a)
        for i in range(nx):
            xh = d.hvec[slot, HV_X, hh, i]
            out[i] += xh.real * c - xh.imag * sn
    for m in range(d.modes[slot, 0]):
        j = d.modes[slot, 1 + m]
        w = d.vec[slot, VEC_WEIGHT, m]
        if w < 0.0:  # a member of the slow block: its series in s
            c = _series(z, m, s, nx)
            for i in range(nx):
                out[i] += d.modal[slot, MODAL_V, i, j].real * c
            continue
        ez = np.exp(d.lam[slot, j] * s) * z[m]
        for i in range(nx):
            out[i] += w * (d.modal[slot, MODAL_V, i, j] * ez).real
    zo = nx * (BLOCK_TERMS + 1)  # the piece's offsets (_start_piece)
    for i in range(nx):
        out[i] += z[zo + i].real


@_borrowing
def _propagate_modal(d, slot, z, ang, s, out, Y, Ytmp, zt, tangent, work):
    """out ← x(s) in the system of `slot`; with tangent also Y ← exp(A s) Y, mode by mode (never
    forming exp(A s): 2·nx² flops a mode and column instead of nx³ + nx² a column)."""
    _modal_state(d, slot, z, ang, s, out)
    if not tangent:
        return
    nx = out.shape[0]
    p = Y.shape[1]
    for i in range(nx):
        for k in range(p):
            Ytmp[i, k] = 0.0
    blk = _block_size(d, slot)
    if blk:  # the slow block: U_N exp(A_N s) W_N Y, the series in Horner form
        WY, E, T = work[0], work[1], work[2]
        for m in range(blk):
            for k in range(p):
                acc = 0.0
                for b in range(nx):
                    acc += d.modal[slot, MODAL_VINV, m, b].real * Y[b, k]
                WY[m, k] = acc
                E[m, k] = acc
        for kk in range(BLOCK_TERMS, 0, -1):
            for m in range(blk):
                for k in range(p):
                    acc = 0.0
                    for q in range(blk):
                        acc += d.mat[slot, SYS_AN, m, q] * E[q, k]
                    T[m, k] = acc
            for m in range(blk):
                for k in range(p):
                    E[m, k] = WY[m, k] + s / kk * T[m, k]
        for i in range(nx):
            for m in range(blk):
                v = d.modal[slot, MODAL_V, i, m].real
                for k in range(p):
                    Ytmp[i, k] += v * E[m, k]
    for m in range(d.modes[slot, 0]):
        j = d.modes[slot, 1 + m]
        w = d.vec[slot, VEC_WEIGHT, m]
        if w < 0.0:  # a member of the slow block (above)
            continue
        e = np.exp(d.lam[slot, j] * s)
        for k in range(p):
            acc = 0j
            for b in range(nx):
                acc += d.modal[slot, MODAL_VINV, j, b] * Y[b, k]
            zt[k] = w * e * acc
        for i in range(nx):
            v = d.modal[slot, MODAL_V, i, j]
            for k in range(p):
                Ytmp[i, k] += (v * zt[k]).real
    _copy2(Ytmp, Y)


@_borrowing
def _start_piece(d, slot, z, ang, x, dd, vv, tmp):
    """Start a piece from the state itself: offsets in z that make the modal form give x, δ = dd and
    δ̇ = vv at s = 0 exactly (x(s) = x + X(s) − X(0)).  The modal form reproduces a state only to
    |V V⁻¹ − I|·|x| (1.9e-12 m of δ on a 5-MW mesh, 1e-14 m beside a δ scale of 1e-5), and two meshes
    switching within picoseconds of each other (identical planets) then put the first one back across
    the surface it had just crossed: chatter."""
    nx, M = d.cd.shape[1], d.cd.shape[0]
    zo = nx * (BLOCK_TERMS + 1)
    _modal_state(d, slot, z, ang, 0.0, tmp)
    for i in range(nx):
        z[zo + i] = x[i] - tmp[i]
    for j in range(M):
        m0, v0 = _delta_at(d, slot, j, z, ang, 0.0)
        z[zo + nx + j] = dd[j] - m0
        z[zo + nx + M + j] = vv[j] - v0


@_borrowing
def _root(d, slot, jm, z, ang, thr, a, fa, c, fc):
    """Root of δ_jm(s) − thr in [a, c], sign(fa) ≠ sign(fc): Newton on the exact δ, δ̇ from the
    secant guess, falling back to bisection whenever a step leaves the bracket."""
    ftol = 1e-15 * (d.mesh[jm, AMPLITUDE] + d.mesh[jm, BACKLASH] + abs(d.mesh[jm, EM]))
    s = (a * fc - c * fa) / (fc - fa)
    if not (a < s < c):
        s = 0.5 * (a + c)
    for _ in range(80):
        fs, vs = _delta_at(d, slot, jm, z, ang, s)
        fs -= thr
        # converged in δ, or in time (the Newton step below 1e-15 of the step: δ's own rounding)
        if abs(fs) <= ftol or abs(fs) <= 1e-15 * d.h * abs(vs):
            return s
        if (fs > 0) == (fa > 0):
            a, fa = s, fs
        else:
            c, fc = s, fs
        if c - a < 1e-14 * d.h:
            break
        s_new = s - fs / vs if vs != 0.0 else 0.5 * (a + c)
        s = s_new if a < s_new < c else 0.5 * (a + c)
    return c


@_borrowing
def _rate_root(d, slot, jm, z, ang, a, va, c):
    """Zero of δ̇_jm in [a, c] (sign change given, va = δ̇(a)) on the exact modal form: regula falsi
    with the Illinois step (superlinear: a handful of evaluations where bisection needs ~47), the
    bracket kept, to 1e-14 of the step."""
    vc = _delta_at(d, slot, jm, z, ang, c)[1]
    if va == 0.0:
        return a
    if vc == 0.0 or (vc > 0) == (va > 0):
        return c  # no sign change left (rounding at the end): the end is the extremum
    side = 0
    for _ in range(100):
        if c - a <= 1e-14 * d.h:
            break
        m = (a * vc - c * va) / (vc - va)
        if not (a < m < c):
            m = 0.5 * (a + c)
        vm = _delta_at(d, slot, jm, z, ang, m)[1]
        if vm == 0.0:
            return m
        if (vm > 0) == (va > 0):
            a, va = m, vm
            if side == -1:
                vc *= 0.5
            side = -1
        else:
            c, vc = m, vm
            if side == 1:
                va *= 0.5
            side = 1
    return 0.5 * (a + c)


@njit(cache=True, error_model="numpy", inline="always")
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


@njit(cache=True, error_model="numpy", inline="always")
def _thresholds(r, b, k):
    """k-th surface bounding contact state r: (thr, sign, entered state); inside is sign·(δ − thr) > 0.
    Returns sign = 0 when state r has fewer surfaces."""
    if r == DRIVE:
        return (b, 1.0, FREE if b > 0.0 else BACK) if k == 0 else (0.0, 0.0, r)
    if r == BACK:
        return (-b, -1.0, FREE if b > 0.0 else DRIVE) if k == 0 else (0.0, 0.0, r)
    return (b, -1.0, DRIVE) if k == 0 else (-b, 1.0, BACK)


@njit(cache=True, error_model="numpy", inline="always")
def _graze_suspect(r, b, d0, v0, d1, v1, h):
    """Could δ touch a surface of state r inside a step that starts and ends in state r?
    The cubic Hermite bound is within O(h⁴) of the exact minimum; the margin covers that."""
    margin = 0.05 * h * (abs(v0) + abs(v1))
    for k in range(2):
        thr, sign, _ = _thresholds(r, b, k)
        if sign == 0.0:
            break
        if _hermite_min(sign * (d0 - thr), sign * v0 * h, sign * (d1 - thr), sign * v1 * h) < margin:
            return True
    return False


@njit(cache=True, error_model="numpy", inline="always")
def _first_crossing(d, slot, jm, r, z, ang, length, d0, v0, d1, v1, on_surface):
    """Earliest s in [0, length] where δ of mesh jm leaves its state r: (s, entered state,
    surface δ value), or (-1, r, 0).

    (d0, v0), (d1, v1): δ and δ̇ at the piece's start and end.
    on_surface: the piece starts on the surface just crossed (+1: δ = +b, -1: δ = −b, 0: no).
    There g(0) = 0 exactly, whatever rounding says, so that crossing is never found again
    (likewise a start within rounding of a surface).  With at most one extremum of δ per
    step, δ leaves through a surface either by ending outside it (one root) or by an
    interior extremum beyond it (a root before the extremum); a piece that starts on the
    surface and ends outside returns after its extremum.  Extrema are located exactly (zero
    of δ̇), so a dip of any depth is found at any step size.
    """
    best_s, best_r, best_thr = -1.0, r, 0.0
    if length <= 1e-13 * d.h:
        return best_s, best_r, best_thr
    b = d.mesh[jm, BACKLASH]
    gtol = 1e-12 * (d.mesh[jm, AMPLITUDE] + b + abs(d.mesh[jm, EM]))
    for k in range(2):
        thr, sign, nr = _thresholds(r, b, k)
        if sign == 0.0:
            break
        g0 = sign * (d0 - thr)
        on = (on_surface != 0 and thr == on_surface * b) or abs(g0) <= gtol
        if on:
            g0 = 0.0
        gv0, g1, gv1 = sign * v0, sign * (d1 - thr), sign * v1
        inside = sign * 1e-300  # f = δ − thr just inside the state
        s_hit = -1.0
        if g0 < 0.0:
            s_hit = 0.0  # starts outside: only a zero-width dead zone (b = 0) gets here
        elif g1 < 0.0:
            if not on:
                s_hit = _root(d, slot, jm, z, ang, thr, 0.0, d0 - thr, length, d1 - thr)
            elif gv0 <= 0.0:
                s_hit = 0.0  # on the surface, moving out: leaves at once
            elif gv1 < 0.0:  # in and out again: the way out lies beyond the extremum
                se = _rate_root(d, slot, jm, z, ang, 0.0, v0, length)
                fe = _delta_at(d, slot, jm, z, ang, se)[0] - thr
                s_hit = _root(d, slot, jm, z, ang, thr, se, fe, length, d1 - thr) if sign * fe > 0.0 else se
            else:
                s_hit = _root(d, slot, jm, z, ang, thr, 0.0, inside, length, d1 - thr)
        elif gv0 < 0.0 < gv1 and not on:  # a dip inside the step: is its bottom outside?
            se = _rate_root(d, slot, jm, z, ang, 0.0, v0, length)
            fe = _delta_at(d, slot, jm, z, ang, se)[0] - thr
            if sign * fe < 0.0:
                s_hit = _root(d, slot, jm, z, ang, thr, 0.0, d0 - thr, se, fe)
        if s_hit >= 0.0 and (best_s < 0.0 or s_hit < best_s):
            best_s, best_r, best_thr = s_hit, nr, thr
    return best_s, best_r, best_thr


@_borrowing
def _extremum(d, slot, jm, z, ang, length, v_start, stats):
    """Widen [stats[jm, 2], stats[jm, 3]] = [δmin, δmax] by δ at the zero of δ̇ in (0, length)."""
    v = _delta_at(d, slot, jm, z, ang, _rate_root(d, slot, jm, z, ang, 0.0, v_start, length))[0]
    stats[jm, 2] = min(stats[jm, 2], v)
    stats[jm, 3] = max(stats[jm, 3], v)


@_compiled_only
def _matmul_into(A, Y, tmp):
    """Y ← A Y (explicit loops: BLAS call overhead dominates at this size)."""
    _product(A, Y, tmp)
    _copy2(tmp, Y)


@_compiled_only
def _product(A, B, out):
    """out ← A B (A square and small, B n × p)."""
    n, p = B.shape
    for a in range(n):
        for c in range(p):
            acc = 0.0
            for q in range(n):
                acc += A[a, q] * B[q, c]
            out[a, c] = acc


@_compiled_only
def _copy2(src, dst):
    for i in range(src.shape[0]):
        for j in range(src.shape[1]):
            dst[i, j] = src[i, j]


@_compiled_only
def _rhs_slot(d, slot, x, ang, out):
    nx = x.shape[0]
    for i in range(nx):
        acc = d.vec[slot, VEC_G, i]
        for j in range(nx):
            acc += d.mat[slot, SYS_A, i, j] * x[j]
        out[i] = acc
    for hh in range(d.harm.shape[0]):
        c, s = math.cos(ang[hh]), math.sin(ang[hh])
        for i in range(nx):
            gh = d.hvec[slot, HV_G, hh, i]
            out[i] += gh.real * c - gh.imag * s


@njit(cache=True, error_model="numpy", inline="always")
def _saltation(d, jm, slot_old, slot_new, x, ang, v, Y):
    """Y ← S Y at a crossing of mesh jm where the vector field jumps (contact-only mesh damping):
    S = I + (f_new − f_old) ∇δᵀ / δ̇."""
    nx = x.shape[0]
    f_old = np.empty(nx)
    f_new = np.empty(nx)
    _rhs_slot(d, slot_old, x, ang, f_old)
    _rhs_slot(d, slot_new, x, ang, f_new)
    for k in range(Y.shape[1]):  # column by column: the column's δ-row product is taken before it changes
        acc = 0.0
        for j in range(nx):
            acc += d.cd[jm, j] * Y[j, k]
        for i in range(nx):
            Y[i, k] += (f_new[i] - f_old[i]) * acc / v


@njit(cache=True, error_model="numpy", inline="always")
def _stage_events(d, k, ev_s, ev_mesh, ev_bit):
    """Stage code at the start of step k and the wave switches inside it (offset, mesh, new
    bit), sorted by offset: mesh j is in its one-pair stage (bit 1) while its phase fraction
    (behind its lag km_lag) is ≥ ε_j − 1, and returns to two pairs at each of its period starts.
    Smooth waves add the step's place k mod L in their joint period, above the bits."""
    stage = 0
    count = 0
    M = d.cd.shape[0]
    for j in range(M):
        if d.mesh_i[j, RADIX]:  # smooth waves: one system per step phase (Tables.magnus_system), no switch inside
            stage = (k % d.mesh_i[j, RADIX]) << M
            break
    for j in range(M):
        if not d.mesh_i[j, WAVED]:
            continue
        p = d.mesh_i[j, PERIODS]
        a = (p * k) % d.N - d.mesh[j, LAG]   # mesh phase at the step start, in units of 1/N period
        if a < 0.0:
            a += d.N
        u = d.mesh[j, SWITCH] * d.N
        if a >= u:
            stage |= 1 << j
        if a < u < a + p:
            ev_s[count], ev_mesh[count], ev_bit[count] = (u - a) / p * d.h, j, 1
            count += 1
        if a + p > d.N:
            ev_s[count], ev_mesh[count], ev_bit[count] = (d.N - a) / p * d.h, j, 0
            count += 1
    for i in range(1, count):  # insertion sort: a handful of events at most
        m = i
        while m > 0 and ev_s[m] < ev_s[m - 1]:
            ev_s[m], ev_s[m - 1] = ev_s[m - 1], ev_s[m]
            ev_mesh[m], ev_mesh[m - 1] = ev_mesh[m - 1], ev_mesh[m]
            ev_bit[m], ev_bit[m - 1] = ev_bit[m - 1], ev_bit[m]
            m -= 1
    return stage, count


@_borrowing
def _rebase(d, slot, tau):
    """A torque ramp: the particular solution of the system in ``slot`` restarted at τ (the modal form
    restarts it at every piece start): VEC_XC = P0 + P1 τ + P2 τ², VEC_XV = P1 + 2 P2 τ, and their
    δ, δ̇ projections; the slow block's forcing at τ."""
    _block_ramp(d, slot, tau)
    nx = d.cd.shape[1]
    for i in range(nx):
        p1, p2 = d.vec[slot, VEC_P1, i], d.vec[slot, VEC_P2, i]
        d.vec[slot, VEC_XC, i] = d.vec[slot, VEC_P0, i] + p1 * tau + p2 * (tau * tau)
        d.vec[slot, VEC_XV, i] = p1 + 2.0 * p2 * tau
    for j in range(d.cd.shape[0]):
        dc = dv = vc = vv = 0.0
        for i in range(nx):
            dc += d.cd[j, i] * d.vec[slot, VEC_XC, i]
            dv += d.cd[j, i] * d.vec[slot, VEC_XV, i]
            vc += d.cv[j, i] * d.vec[slot, VEC_XC, i]
            vv += d.cv[j, i] * d.vec[slot, VEC_XV, i]
        d.proj[slot, PR_DC, j], d.proj[slot, PR_DV, j] = dc, dv
        d.proj[slot, PR_VC, j], d.proj[slot, PR_VV, j] = vc, vv


@_compiled_only
def _block_ramp(d, slot, tau):
    """A torque ramp: the slow block's forcing at τ, W_N g(T(τ)) and its rate W_N G Ṫ (VEC_GN, VEC_GD)."""
    q = d.torques.shape[1]
    for m in range(_block_size(d, slot)):
        gn, gd = d.vec[slot, VEC_GN0, m], 0.0
        for c in range(q):
            rate = d.torques[TQ_RATE, c]
            gn += d.mat[slot, RAMP_WG, m, c] * (d.torques[TQ_T, c] - d.torques[TQ_0, c] + rate * tau)
            gd += d.mat[slot, RAMP_WG, m, c] * rate
        d.vec[slot, VEC_GN, m], d.vec[slot, VEC_GD, m] = gn, gd


@njit(cache=True, error_model="numpy", inline="always")
def _slow_step(d, k, x, Y, stats, state, code, stage, slot, cur_key, n_ev, ev_s, ev_mesh, ev_bit, tangent, record,
               d0, v0, xs, z, ang0, ang, dd, vv, zt, Ytmp, Ysave, stats_save, tau0, need):
    """One step that may change contact states or stiffness stages, piece by piece in modal form
    (its own function: the loop around it compiles faster).  Returns (status, code, key, slot);
    on MISSING ``need[:M + 1]`` holds the contact states and stage of the system needed, and Y,
    stats and state are those at the step start (kept in ``need[M + 1:]``) and x is untouched.  tau0: the step start's τ of a torque
    ramp (Data.ramped)."""
    N, h = d.N, d.h
    nx = x.shape[0]
    M = d.cd.shape[0]
    H = d.harm.shape[0]
    if tangent:
        _copy2(Y, Ysave)
    if record:
        _copy2(stats, stats_save)
    code_start = code
    for j in range(M):
        need[M + 1 + j] = state[j]
    for hh in range(H):
        ang0[hh] = 2.0 * math.pi * ((d.harm[hh] * k) % N) / N
    s = 0.0
    for a in range(nx):
        xs[a] = x[a]
    for j in range(M):
        dd[j], vv[j] = d0[j], v0[j]
    on_mesh, on_sign = np.int64(-1), np.int64(0)  # typed, not literal: one compiled _first_crossing
    d_end = np.empty(M)
    v_end = np.empty(M)
    x_tmp = np.empty(nx)
    work = np.empty((3, nx, Y.shape[1]))  # the slow block's tangent (_propagate_modal)
    crossings = 0
    iev = 0
    missing = -1
    old_slot = slot
    while True:
        end = ev_s[iev] if iev < n_ev else h
        for hh in range(H):
            ang[hh] = ang0[hh] + d.harm[hh] * d.omega0 * s
        if d.ramped:  # the ramp's particular solution restarted at this piece's start
            _rebase(d, slot, tau0 + s)
        _modal_coeffs(d, slot, xs, ang, z, x_tmp)
        if M > 1 or _block_size(d, slot):  # (one mesh cannot be put back across its surface by another)
            _start_piece(d, slot, z, ang, xs, dd, vv, x_tmp)
        _deltas_at(d, slot, z, ang, end - s, d_end, v_end)
        sc, jc, nr, thr = -1.0, -1, 0, 0.0
        for j in range(M):
            sj, rj, tj = _first_crossing(d, slot, j, state[j], z, ang, end - s, dd[j], vv[j], d_end[j], v_end[j],
                                         on_sign if on_mesh == j else on_sign * 0)
            if sj >= 0.0 and (sc < 0.0 or sj < sc):
                sc, jc, nr, thr = sj, j, rj, tj
        if sc > 0.0 and (record or M > 1):  # (d_end, v_end): δ, δ̇ where this piece ends
            _deltas_at(d, slot, z, ang, sc, d_end, v_end)
        elif sc == 0.0:
            for j in range(M):
                d_end[j], v_end[j] = dd[j], vv[j]
        if record:  # an extremum of some δ inside this piece of the step
            piece = end - s if sc < 0.0 else sc
            if piece > 0.0:
                for j in range(M):
                    if vv[j] * v_end[j] < 0.0:
                        _extremum(d, slot, j, z, ang, piece, vv[j], stats)
        if sc < 0.0:
            _propagate_modal(d, slot, z, ang, end - s, xs, Y, Ytmp, zt, tangent, work)
            if end == h:
                break
            # a stiffness changes at a fixed instant: the state is continuous, no saltation
            s = end
            j = ev_mesh[iev]
            stage = (stage & ~(1 << j)) | (ev_bit[iev] << j)
            iev += 1
            key = _system_key(d, code, stage)
            slot = _find(d, key, state, stage)
            if slot < 0:
                missing = key
                break
            if d.ramped:
                _ramp_slot(d, slot)
            cur_key = key
            on_mesh, on_sign = np.int64(-1), np.int64(0)  # typed, not literal: one compiled _first_crossing
        else:
            _propagate_modal(d, slot, z, ang, sc, xs, Y, Ytmp, zt, tangent, work)
            s += sc
            on_mesh = jc
            on_sign = 1 if thr > 0.0 or (thr == 0.0 and nr == DRIVE) else -1
            old_slot, old_state = slot, state[jc]
            code += (nr - old_state) * d.mesh_i[jc, WEIGHT]
            state[jc] = nr
            key = _system_key(d, code, stage)
            slot = _find(d, key, state, stage)
            if slot < 0:
                missing = key
                break
            if d.ramped:
                _ramp_slot(d, slot)
            cur_key = key
            if record:
                if nr == DRIVE:
                    stats[jc, 0] += 1.0
                elif nr == BACK:
                    stats[jc, 1] += 1.0
                stats[jc, 4 + nr] = 1.0
            crossings += 1
            if crossings > MAX_CROSSINGS_PER_STEP * M:
                return TOO_MANY_SWITCHES, code, cur_key, slot
        # δ and δ̇ of every mesh at the new piece start (the crossing mesh: on its surface).  With
        # several meshes they carry over from the piece just ended, whose modal form located the
        # crossings: recomputed from xs they would jump by the modal round trip, enough to put a mesh
        # that switched an instant before back across its surface (identical planets: chatter).  A
        # single mesh is pinned to its surface below.
        for hh in range(H):
            ang[hh] = ang0[hh] + d.harm[hh] * d.omega0 * s
        if M > 1:
            for j in range(M):
                dd[j], vv[j] = d_end[j], v_end[j]
        else:
            for j in range(M):
                w = d.mesh[j, OMEGA]
                a_j = ang[d.mesh_i[j, HARMONIC]] + d.mesh[j, PHI]
                dj = -d.mesh[j, EM] - d.mesh[j, ER] * math.sin(a_j)
                vj = -d.mesh[j, ER] * w * math.cos(a_j)
                for a in range(nx):
                    dj += d.cd[j, a] * xs[a]
                    vj += d.cv[j, a] * xs[a]
                dd[j], vv[j] = dj, vj
            for r in range(M, d.mesh.shape[0]):  # te_harmonics terms
                j = d.mesh_i[r, OWNER]
                a_j = ang[d.mesh_i[r, HARMONIC]] + d.mesh[r, PHI]
                dd[j] -= d.mesh[r, ER] * math.sin(a_j)
                vv[j] -= d.mesh[r, ER] * d.mesh[r, OMEGA] * math.cos(a_j)
        if on_mesh >= 0 and sc >= 0.0:
            dd[on_mesh] = thr  # on the surface by construction
            if tangent and d.contact_damping and vv[on_mesh] != 0.0:
                _saltation(d, on_mesh, old_slot, slot, xs, ang, vv[on_mesh], Y)
    if missing >= 0:  # back to the start of the step: the caller builds the system and resumes
        if tangent:
            _copy2(Ysave, Y)
        if record:
            _copy2(stats_save, stats)
        for j in range(M):
            need[j] = state[j]
            state[j] = need[M + 1 + j]
        need[M] = stage
        return MISSING, code_start, cur_key, slot
    for a in range(nx):
        x[a] = xs[a]
    return OK, code, cur_key, slot


@njit(cache=True, error_model="numpy")
def _run(d, x, n0, state, nsteps, i0, Y, log_r, qr_every, record, samples, poincare, cum_log, stats, need):
    """Advance from step i0 to nsteps of global steps n0 + i (t = (n0 + i)·h); see the Python API.

    x, Y, log_r and ``state`` (the contact state of every mesh) are updated in place; Y of shape
    (0, 0) skips the tangent dynamics, and qr_every = 0 propagates Y without re-orthonormalisation.
    stats (M, 7) accumulates per mesh [drive onsets, back onsets, δmin, δmax, visited BACK, FREE,
    DRIVE] when record is set.  Returns (status, step index): on MISSING ``need`` holds the contact
    states and stage code of the system needed, and the state, tangent and statistics are those at
    the start of that step, so the call can resume there.
    """
    N = d.N
    h = d.h
    nx = x.shape[0]
    M = d.cd.shape[0]
    H = d.harm.shape[0]
    tangent = Y.shape[0] == nx
    xn = np.empty(nx)
    xs = np.empty(nx)
    x_start = np.empty(nx)
    xp0 = np.empty(nx)
    xp1 = np.empty(nx)
    xcl = np.empty(nx)
    xvl = np.empty(nx)
    xql = np.empty(nx)
    zt = np.empty(Y.shape[1], dtype=np.complex128)
    Ytmp = np.empty(Y.shape)
    Ysave = np.empty(Y.shape)
    stats_save = np.empty((M, 7))
    z = np.empty(nx * (BLOCK_TERMS + 2) + 2 * M, dtype=np.complex128)  # modal coefficients, the slow block's series, offsets
    wave0 = np.empty((H, 2))
    wave1 = np.empty((H, 2))
    err1 = np.empty((M, 2))
    ang0 = np.empty(H)
    ang = np.empty(H)
    d0 = np.empty(M)
    v0 = np.empty(M)
    d1 = np.empty(M)
    v1 = np.empty(M)
    dd = np.empty(M)
    vv = np.empty(M)
    ev_s = np.empty(2 * M)
    ev_mesh = np.empty(2 * M, dtype=np.int64)
    ev_bit = np.empty(2 * M, dtype=np.int64)
    code = _contact_key(d, state)
    flags = record and samples.shape[1] > nx  # the torque-ramp driver's per-step contact states
    back0 = np.empty(M)
    drive0 = np.empty(M)
    jp = (n0 + i0) // N - n0 // N   # period ends passed before step i0
    cur_key = -1
    slot = -1
    xp_slot = -1
    view_slot = -1
    Phi, xc_slot, xv_slot, xh = d.mat[0, SYS_EXP], d.vec[0, VEC_XC], d.vec[0, VEC_XV], d.hvec[0, HV_X]
    stage, n_ev = 0, 0
    _phases(d, (n0 + i0) % N, wave1, err1)
    for j in range(M):  # δ, δ̇ at the first step's start; each later step starts where the last ended
        dj1, vj1 = -err1[j, 0], -err1[j, 1]
        for a in range(nx):
            dj1 += d.cd[j, a] * x[a]
            vj1 += d.cv[j, a] * x[a]
        d1[j], v1[j] = dj1, vj1
    for i in range(i0, nsteps):
        n = n0 + i
        k = n % N
        if d.any_waved:
            stage, n_ev = _stage_events(d, k, ev_s, ev_mesh, ev_bit)
        key = _system_key(d, code, stage)
        if key != cur_key:
            slot = _find(d, key, state, stage)
            if slot < 0:
                for j in range(M):
                    need[j] = state[j]
                need[M] = stage
                return MISSING, i
            if d.ramped:
                _ramp_slot(d, slot)
            cur_key = key
        for a in range(nx):
            x_start[a] = x[a]
        if flags:
            for j in range(M):
                back0[j] = stats[j, 1]
                drive0[j] = stats[j, 0]
        # fast path: the whole step inside one linear system.  The step end's phases and x_p
        # are the next step's start (computed once).
        for hh in range(H):
            wave0[hh, 0], wave0[hh, 1] = wave1[hh, 0], wave1[hh, 1]
        if d.tabulated:  # inline: a call that takes the whole Data costs more than the step
            for hh in range(H):
                wave1[hh, 0], wave1[hh, 1] = d.wave[k + 1, hh, 0], d.wave[k + 1, hh, 1]
            for j in range(M):
                err1[j, 0], err1[j, 1] = d.err[k + 1, j, 0], d.err[k + 1, j, 1]
        else:
            _phases(d, k + 1, wave1, err1)
        if slot != view_slot:  # views made once per system met, not per step (each costs two refcount atomics)
            Phi, xc_slot, xv_slot, xh = d.mat[slot, SYS_EXP], d.vec[slot, VEC_XC], d.vec[slot, VEC_XV], d.hvec[slot, HV_X]
            view_slot = slot
        if d.ramped:  # torque ramp: x_p and its slope at this step's start (no reuse of the last step's end)
            tau = i * h
            for a in range(nx):
                p1, p2 = d.vec[slot, VEC_P1, a], d.vec[slot, VEC_P2, a]
                xcl[a] = d.vec[slot, VEC_P0, a] + p1 * tau + p2 * (tau * tau)
                xvl[a] = p1 + 2.0 * p2 * tau
                xql[a] = p2 * (h * h)
            xp_slot = -1
        xc, xv = (xcl, xvl) if d.ramped else (xc_slot, xv_slot)
        if xp_slot == slot:
            for a in range(nx):
                xp0[a] = xp1[a]
        for a in range(nx):
            p1 = xc[a]
            for hh in range(H):
                p1 += xh[hh, a].real * wave1[hh, 0] - xh[hh, a].imag * wave1[hh, 1]
            xp1[a] = p1
            if xp_slot != slot:
                p0 = xc[a]
                for hh in range(H):
                    p0 += xh[hh, a].real * wave0[hh, 0] - xh[hh, a].imag * wave0[hh, 1]
                xp0[a] = p0
        xp_slot = slot
        for a in range(nx):
            acc = xp1[a] + xv[a] * h
            if d.ramped:
                acc += xql[a]
            for bb in range(nx):
                acc += Phi[a, bb] * (x[bb] - xp0[bb])
            xn[a] = acc
        if d.vec[slot, VEC_WEIGHT, 0] < 0.0:  # the slow block's forced response over the step
            if d.ramped:
                blk = _block_size(d, slot)
                _block_ramp(d, slot, i * h)
                _block_forced(d.mat[slot, SYS_AN], d.modal[slot, MODAL_V], d.vec[slot, VEC_GN], d.vec[slot, VEC_GD],
                              blk, h, xn)
            else:
                for a in range(nx):
                    xn[a] += d.vec[slot, VEC_QH, a]
        suspect = n_ev > 0
        for j in range(M):  # the step start's δ, δ̇: the last step's end (the same sums on the same x)
            dj0, vj0, dj1, vj1 = d1[j], v1[j], -err1[j, 0], -err1[j, 1]
            for a in range(nx):
                dj1 += d.cd[j, a] * xn[a]
                vj1 += d.cv[j, a] * xn[a]
            d0[j], v0[j], d1[j], v1[j] = dj0, vj0, dj1, vj1
            if not suspect:
                b = d.mesh[j, BACKLASH]
                suspect = _region(dj1, b) != state[j] or _graze_suspect(state[j], b, dj0, vj0, dj1, vj1, h)
        if not suspect:
            for a in range(nx):
                x[a] = xn[a]
            if tangent:
                _matmul_into(Phi, Y, Ytmp)
        else:
            status, code, cur_key, slot = _slow_step(
                d, k, x, Y, stats, state, code, stage, slot, cur_key, n_ev, ev_s, ev_mesh, ev_bit, tangent, record,
                d0, v0, xs, z, ang0, ang, dd, vv, zt, Ytmp, Ysave, stats_save, i * h, need)
            if status != OK:
                return status, i
            for j in range(M):
                dj1, vj1 = -err1[j, 0], -err1[j, 1]
                for a in range(nx):
                    dj1 += d.cd[j, a] * x[a]
                    vj1 += d.cv[j, a] * x[a]
                d1[j], v1[j] = dj1, vj1
            xp_slot = -1  # x_p at the step end was for the step's first system
        if record:
            for a in range(nx):
                samples[i, a] = x_start[a]
            have_z = False
            for j in range(M):
                stats[j, 4 + state[j]] = 1.0
                if flags:  # a flank's contact at the step end or entered during it; the region at the step start
                    samples[i, nx + j] = 1.0 if state[j] == BACK or stats[j, 1] != back0[j] else 0.0
                    samples[i, nx + M + j] = _region(d0[j], d.mesh[j, BACKLASH])
                    samples[i, nx + 2 * M + j] = 1.0 if state[j] == DRIVE or stats[j, 0] != drive0[j] else 0.0
                stats[j, 2] = min(stats[j, 2], d1[j])
                stats[j, 3] = max(stats[j, 3], d1[j])
                # exact interior extremum: δ̇ changes sign within a single-system step
                if v0[j] * v1[j] < 0.0 and not suspect:
                    if not have_z:
                        for hh in range(H):
                            ang0[hh] = 2.0 * math.pi * ((d.harm[hh] * k) % N) / N
                        if d.ramped:
                            _rebase(d, slot, i * h)
                        _modal_coeffs(d, slot, x_start, ang0, z, xn)
                        have_z = True
                    _extremum(d, slot, j, z, ang0, h, v0[j], stats)
        if tangent and qr_every > 0 and ((n + 1) % qr_every == 0 or (k + 1) == N):
            qr_reorthonormalize(Y, log_r)
        if k + 1 == N:
            for j in range(M):  # a diverging state is caught at the period end (NaN fails the test too)
                if not (abs(d1[j]) < BLOWUP_M and math.isfinite(v1[j])):
                    return DIVERGED, i
            if jp < poincare.shape[0]:
                for a in range(nx):
                    poincare[jp, a] = x[a]
                    cum_log[jp, a] = log_r[a]
            jp += 1
    return OK, nsteps


def loop_helpers(data: Data) -> list:
    """(dispatcher, signature) of the propagation loop's compiled helpers, with the argument types
    the loop calls them with.

    ``gearstudy warm`` compiles them into numba's cache in a helper
    process before this one types the loop, which then loads them (compiling a helper is ~40 % of
    compiling the loop).  A signature that drifts from the loop's costs only time: the loop compiles
    that helper again (warm reports it).

    Parameters
    ----------
    data : Data
        A case's ``Tables.data`` (its numba type fixes the signatures).

    Returns
    -------
    list
        (dispatcher, argument types) pairs.
    """
    from numba import typeof, types

    D, i, f = typeof(data), types.int64, types.float64
    v, c, m = types.float64[::1], types.complex128[::1], types.float64[:, ::1]
    return [(_deltas_at, (D, i, c, v, f, v, v)), (_delta_at, (D, i, i, c, v, f)),
            (_propagate_modal, (D, i, c, v, f, v, m, m, c, types.boolean, types.float64[:, :, ::1])), (_root, (D, i, i, c, v, f, f, f, f, f)),
            (_rate_root, (D, i, i, c, v, f, f, f)), (_rebase, (D, i, f)), (_ramp_slot, (D, i)),
            (_modal_coeffs, (D, i, v, v, c, v)),
            (_extremum, (D, i, i, c, v, f, f, m)), (_rhs_slot, (D, i, v, v, v)), (_matmul_into, (m, m, m)),
            (_copy2, (m, m)), (_find, (D, i, types.int64[::1], i)), (_block_size, (D, i)), (_block_ramp, (D, i, f)),
            (_start_piece, (D, i, c, v, v, v, v, v)), (_modal_state, (D, i, c, v, f, v)),
            (_block_forced, (m, types.complex128[:, ::1], v, v, i, f, v))]


# ---------------------------------------------------------------- torque ramps (a turbulent input)
#
# Input torques T (q of them) linear in time within a piece, T(τ) = T_a + Ṫ τ, enter the forcing
# affinely, g(T) = g(T0) + G (T − T0) (they do not enter A).  Per system the exact particular
# solution of that forcing is a polynomial in τ (+ the harmonics): in modal coordinates a mode with
# λ ≠ 0 follows the ramp with an affine lag, a zero mode (a free flight: a body or planet with no
# restoring force) integrates it.  With A⁺ the inverse of A on its nonzero modes and Π the
# projector on the zero ones, S = −A⁺G (the rest state's sensitivity to the torques), W = A⁺S (the
# lag per unit Ṫ) and Z = ΠG (the torques' share that accelerates a free flight):
#
#     x_p(τ) = p0 + p1 τ + p2 τ²,   p0 = x_c(T_a) + W Ṫ,   p1 = x_v(T_a) + S Ṫ,   p2 = Z Ṫ / 2,
#
# x_c(T_a) = x_c0 + S (T_a − T0), x_v(T_a) = x_v0 + Z (T_a − T0) (x_c0, x_v0: the particular
# solution the system was built with, x_v0 ≠ 0 only for a drifting free flight); then
# A p0 + g(T_a) = p1, A p1 + G Ṫ = 2 p2 and A p2 = 0.  Without a zero mode A⁺ = A⁻¹, Z = 0 and
# x_p is affine.  They go in VEC_P0, VEC_P1, VEC_P2; with Data.ramped the loop restarts x_p at τ at
# every step and piece start instead of reusing the translation-invariant drift form.  The
# saltation matrix needs only differences of the systems' forcing, which the torques do not
# change, so VEC_G is left as built.  The tables grow as the run meets new contact regions
# (Tables._build calls TorqueRamp.add): a train of many meshes visits a few of its 3^M regions.

class TorqueRamp(NamedTuple):
    """What a torque ramp's tables were prepared with (the per-slot tables are in Data.mat).

    The per-slot tables S, W, Z ride in ``Data.mat`` (RAMP_S, RAMP_W, RAMP_Z) and the particular
    solution's parts in ``Data.vec``; see the notes above this class in the source:
    x_p(τ) = p0 + p1 τ + p2 τ², exact for torques linear in time.

    Attributes
    ----------
    G : numpy.ndarray
        (nx, q) ∂g/∂T of the integrated state (per N·m), one column per torque.
    T0 : numpy.ndarray
        (q,) the torques the tables were built with (N·m).
    """

    G: np.ndarray    # (nx, q) ∂g/∂T of the integrated state
    T0: np.ndarray   # (q,) the torques the tables were built with

    def add(self, tab: "Tables", slot: int) -> None:
        """Tabulate S, W, Z, x_c0, x_v0 of the system just built in ``slot`` (its particular
        solution is set when the loop meets it).

        Parameters
        ----------
        tab : Tables
            The tables carrying this ramp.
        slot : int
            The system's slot.
        """
        d = tab.data
        A = d.mat[slot, SYS_A]
        lam = d.lam[slot]
        zero = lam == 0.0
        blk = int(np.sum(d.vec[slot, VEC_WEIGHT] < 0.0))
        q = self.G.shape[1]
        if blk:  # the slow block carries its own forcing (W_N G); the particular solution is the rest's
            V, Vinv = d.modal[slot, MODAL_V], d.modal[slot, MODAL_VINV]
            inv = np.zeros(len(lam), dtype=complex)
            inv[blk:] = 1.0 / lam[blk:]
            Gm = Vinv @ self.G
            S = -(V @ (inv[:, None] * Gm)).real
            W = -(V @ ((inv * inv)[:, None] * Gm)).real
            Z = np.zeros_like(S)
            d.mat[slot, RAMP_WG, :blk, :q] = Gm[:blk].real
        elif zero.any():  # a free flight: A⁺ and Π from its modal form
            V, Vinv = d.modal[slot, MODAL_V], d.modal[slot, MODAL_VINV]
            inv = np.where(zero, 0.0, 1.0 / np.where(zero, 1.0, lam))
            Gm = Vinv @ self.G
            S = -(V @ (inv[:, None] * Gm)).real
            W = -(V @ ((inv * inv)[:, None] * Gm)).real
            Z = (V @ (zero[:, None] * Gm)).real
        else:
            S = -np.linalg.solve(A, self.G)
            W = np.linalg.solve(A, S)
            Z = np.zeros_like(S)
        d.mat[slot, RAMP_S, :, :q], d.mat[slot, RAMP_W, :, :q], d.mat[slot, RAMP_Z, :, :q] = S, W, Z
        d.modes[slot, -1] = 0


def torque_ramp(tab: Tables, G: np.ndarray, T0) -> TorqueRamp:
    """Prepare tab for torque ramps: switch ``data.ramped`` on and tabulate S, W, Z, x_c, x_v of the
    systems built so far and of every system built from now on.

    Parameters
    ----------
    tab : Tables
        The case's tables (modified in place).
    G : numpy.ndarray
        (nx, q) ∂g/∂T of the integrated state, one column per torque.
    T0 : array_like
        (q,) the torques the tables were built with (N·m).

    Returns
    -------
    TorqueRamp
        The ramp, also kept as ``tab.ramp``; set the torques of a call by :func:`set_torque_ramp`
        or run knots by :func:`ramp_run`.

    Raises
    ------
    InputError
        A smooth stiffness wave (km_harmonics): its step systems are Magnus exponentials, whose
        forcing is not the torques' G; or more torques than the state's size.
    RuntimeError
        The tables already carry a ramp.
    """
    if tab.data.mesh_i[:, RADIX].any():
        raise InputError("a torque ramp (turbulent wind) with a smooth stiffness wave (km_harmonics) is not "
                         "supported: its step systems are Magnus exponentials, whose forcing is not the torques' "
                         "G; give the mesh km_var (the rectangular wave) instead")
    if tab.ramp is not None:
        raise RuntimeError("torque_ramp: these tables already carry a ramp")
    G = np.ascontiguousarray(G, dtype=float)
    ramp = TorqueRamp(G, np.asarray(T0, dtype=float).copy())
    d = tab.data
    q, cap = G.shape[1], d.mat.shape[0]
    if q > tab.nx:
        raise InputError(f"a torque ramp on {q} torques: allowed at most {tab.nx} (the state's size)")
    torques = np.zeros((3, q))
    torques[TQ_0] = torques[TQ_T] = ramp.T0
    mat = np.zeros((cap, 7, tab.nx, tab.nx))
    mat[:, :3] = d.mat
    tab.data = d._replace(ramped=1, mat=mat, torques=torques)
    tab.ramp = ramp
    for slot in range(len(tab._keys)):
        ramp.add(tab, slot)
    return ramp


def set_torque_ramp(tab: Tables, ramp: TorqueRamp, T, Tdot) -> None:
    """The next call's torques: T at its first step (τ = 0), rising at Tdot (per s).

    Parameters
    ----------
    tab : Tables
        Tables prepared by :func:`torque_ramp`.
    ramp : TorqueRamp
        Its ramp.
    T : array_like
        (q,) torques at the call's first step (N·m).
    Tdot : array_like
        (q,) their rates (N·m/s).
    """
    d = tab.data
    d.torques[TQ_T], d.torques[TQ_RATE] = np.asarray(T, dtype=float), np.asarray(Tdot, dtype=float)
    d.modes[:, -1] = 0


@_compiled_only
def _ramp_slot(d, slot):
    """The particular solution of the system in ``slot`` for the current block's torques (once per
    block and slot: only the systems a block meets are set)."""
    stamp = d.modes.shape[1] - 1
    if d.modes[slot, stamp] == 1:
        return
    d.modes[slot, stamp] = 1
    nx = d.cd.shape[1]
    q = d.torques.shape[1]
    for i in range(nx):
        p0, p1, p2 = d.vec[slot, VEC_XC0, i], d.vec[slot, VEC_XV0, i], 0.0
        for c in range(q):
            dT, rate = d.torques[TQ_T, c] - d.torques[TQ_0, c], d.torques[TQ_RATE, c]
            p0 += d.mat[slot, RAMP_S, i, c] * dT + d.mat[slot, RAMP_W, i, c] * rate
            p1 += d.mat[slot, RAMP_S, i, c] * rate + d.mat[slot, RAMP_Z, i, c] * dT
            p2 += 0.5 * d.mat[slot, RAMP_Z, i, c] * rate
        d.vec[slot, VEC_P0, i] = p0
        d.vec[slot, VEC_P1, i] = p1
        d.vec[slot, VEC_P2, i] = p2
    for j in range(d.cd.shape[0]):
        da = va = 0.0
        for i in range(nx):
            da += d.cd[j, i] * d.vec[slot, VEC_P2, i]
            va += d.cv[j, i] * d.vec[slot, VEC_P2, i]
        d.proj[slot, PR_DA, j], d.proj[slot, PR_VA, j] = da, va


class RampRun(NamedTuple):
    """Result of ramp_run; per mesh (M,) unless stated.  A mesh's *periods* are its own mesh periods
    (of T0/P_j, P_j mesh periods in T0; the pair's: T0).

    Attributes
    ----------
    region : int
        Contact code at the end.
    status : int
        ``OK``, ``DIVERGED`` or ``TOO_MANY_SWITCHES``.
    steps : int
        Steps done.
    counts : numpy.ndarray
        (M, 3) sample instants in BACK, FREE, DRIVE.
    onsets_drive, onsets_back : numpy.ndarray
        Entries into drive- and back-flank contact.
    dte_min_m, dte_max_m : numpy.ndarray
        Exact extremes of δ_j over the run (m).
    periods : numpy.ndarray
        Mesh periods begun.
    back_periods : numpy.ndarray
        Mesh periods with a back-flank contact (a step ending in it, or an entry).
    longest_back_run : numpy.ndarray
        The longest run of consecutive such periods.
    knot_periods : numpy.ndarray
        (pieces, M) mesh periods begun in each piece between knots.
    knot_back_periods : numpy.ndarray
        (pieces, M) those of them with a back-flank contact.
    knot_dte_min_m, knot_dte_max_m : numpy.ndarray
        (pieces, M) extremes of δ_j in each piece (m).
    period_force_N : numpy.ndarray or None
        With ``forces``: (M, periods, 2) the smallest and largest total mesh force k_m(t) f(δ) + c δ̇ of
        each of the mesh's periods, over its sample instants (N); rows past a mesh's ``periods`` are NaN.
    period_contact_lost : numpy.ndarray or None
        With ``forces``: (M, periods) bool, the period left drive-flank contact (a step starting
        outside it, or a back-flank contact).
    flank_periods : numpy.ndarray
        (M, 4) the mesh periods touching neither flank, the back flank only, the drive flank only,
        both (a flank touched: a step ending in its contact or entering it).
    """

    region: int
    status: int
    steps: int                 # steps done
    counts: np.ndarray         # (M, 3) sample instants in BACK, FREE, DRIVE
    onsets_drive: np.ndarray
    onsets_back: np.ndarray
    dte_min_m: np.ndarray
    dte_max_m: np.ndarray
    periods: np.ndarray        # mesh periods begun
    back_periods: np.ndarray   # mesh periods with a back-flank contact (a step ending in it, or an entry)
    longest_back_run: np.ndarray   # the longest run of consecutive such periods
    knot_periods: np.ndarray       # (pieces, M) mesh periods begun in each piece between knots
    knot_back_periods: np.ndarray  # (pieces, M) those of them with a back-flank contact
    knot_dte_min_m: np.ndarray     # (pieces, M)
    knot_dte_max_m: np.ndarray     # (pieces, M)
    period_force_N: np.ndarray | None = None       # (M, periods, 2): min, max force of each mesh period
    period_contact_lost: np.ndarray | None = None  # (M, periods) bool
    flank_periods: np.ndarray | None = None        # (M, 4) periods touching neither, back only, drive only, both


RAMP_CALL_STEPS = 1 << 20   # the compiled driver hands back this often (progress lines: ~5 s of a 5-MW run)


def ramp_run(tab: Tables, ramp: TorqueRamp, x: np.ndarray, code: int, knots: np.ndarray, knot_steps: int,
             knot_s: float, progress=None, forces: np.ndarray | None = None) -> RampRun:
    """Advance x (in place) from t = 0 through the torques ``knots`` (K, q), given every
    ``knot_steps`` steps (``knot_s`` seconds) and linear in between (exact: module notes above);
    statistics of the contact states per mesh.

    The particular solution restarts at every piece between knots and, within one, at every
    fundamental period when a piece is whole periods long.  Compiled, except that a system met for
    the first time is built here and the run resumes.

    Parameters
    ----------
    tab : Tables
        Tables prepared by :func:`torque_ramp`.
    ramp : TorqueRamp
        Its ramp.
    x : numpy.ndarray
        (nx,) state at t = 0, overwritten by the state at the end.
    code : int
        Contact code of x at t = 0.
    knots : numpy.ndarray
        (K, q) torques at the knots (N·m), K ≥ 2.
    knot_steps : int
        Steps between knots.
    knot_s : float
        Seconds between knots (knot_steps·h).
    progress : callable, optional
        ``progress(steps done, steps planned)``, called about every RAMP_CALL_STEPS steps.
    forces : numpy.ndarray, optional
        (M, FORCE_COLUMNS) per mesh k_m, its two-pair and one-pair factors, c_m, 1 for contact-only
        damping, the wave's lag (:func:`gearstudy.gearbox.model.mesh_forces_N`'s terms): record each
        mesh period's force extremes (the fatigue histories).

    Returns
    -------
    RampRun
        Status and statistics; a numerical failure ends the run with its status.

    Raises
    ------
    ArithmeticError
        A system met on the way has no modal form (the solver: a failed case).
    """
    knots = np.ascontiguousarray(knots, dtype=float)
    K, M, N = knots.shape[0], tab.M, tab.N
    knot_steps = int(knot_steps)
    block = N if knot_steps % N == 0 else knot_steps
    samples = np.zeros((block, tab.nx + FLAG_COLUMNS * M))  # x, then per step and mesh: _run's flags
    counts = np.zeros((M, 3))
    stats = np.zeros((M, 7))
    stats[:, 2], stats[:, 3] = np.inf, -np.inf
    per = np.zeros((M, 6), dtype=np.int64)   # periods, back periods, current run, longest run, period, its piece
    per[:, 4] = -1
    flag = np.zeros(M)
    kp = np.zeros((K - 1, M), dtype=np.int64)
    kb = np.zeros((K - 1, M), dtype=np.int64)
    kmin = np.full((K - 1, M), np.inf)
    kmax = np.full((K - 1, M), -np.inf)
    pos = np.zeros(3, dtype=np.int64)        # piece, block start in it, step in the block
    state = tab.states_of(code)
    total = (K - 1) * knot_steps
    cap = 0 if forces is None else int(tab.data.mesh_i[:M, PERIODS].max() * total // N + 2)
    fk = np.zeros((M, FORCE_COLUMNS)) if forces is None else np.ascontiguousarray(forces, dtype=float)
    fext = np.full((M, cap, 2), np.nan)
    lost = np.zeros((M, cap))
    run = np.zeros((M, 4))       # the current period's force min, max, contact lost, drive flank touched
    run[:, 0], run[:, 1] = np.inf, -np.inf
    flanks = np.zeros((M, 4))    # periods touching: neither flank, the back only, the drive only, both
    while True:
        status = _ramp_run(tab.data, x, state, knots, knot_steps, block, float(knot_s), pos, samples, counts, stats,
                           per, flag, kp, kb, kmin, kmax, RAMP_CALL_STEPS, tab._need, fk, fext, lost, run, flanks)
        if status == HANDED_BACK:  # after RAMP_CALL_STEPS
            if progress is not None:
                progress(int(pos[0]) * knot_steps + int(pos[1]), (K - 1) * knot_steps)
            continue
        if status != MISSING:
            break
        tab.ensure(tab.code_of(tab._need), int(tab._need[M]))
    code = tab.code_of(state)
    done = int(pos[0]) * knot_steps + int(pos[1]) + int(pos[2])
    return RampRun(int(code), int(status), done, counts, stats[:, 0].astype(np.int64), stats[:, 1].astype(np.int64),
                   kmin.min(axis=0), kmax.max(axis=0), per[:, 0].copy(), per[:, 1].copy(), per[:, 3].copy(), kp, kb,
                   kmin, kmax, None if forces is None else fext[:, :int(per[:, 0].max()) if M else 0],
                   None if forces is None else lost[:, :int(per[:, 0].max()) if M else 0] > 0, flanks)


@njit(cache=True, error_model="numpy", inline="always")
def _close_period(per, flag, kp, kb, j, fext, lost, run, flanks):
    """Mesh j's current period ends: count it (in the piece it began in), its back-flank contact and the
    flanks it touched (flanks[j]: none, back only, drive only, both); with force histories, store its
    force extremes and whether it lost drive contact."""
    if per[j, 4] < 0:
        return
    flanks[j, np.int64(flag[j] > 0.0) + 2 * np.int64(run[j, 3] > 0.0)] += 1.0
    if per[j, 0] < fext.shape[1]:
        fext[j, per[j, 0], 0], fext[j, per[j, 0], 1] = run[j, 0], run[j, 1]
        lost[j, per[j, 0]] = max(run[j, 2], flag[j])
    run[j, 0], run[j, 1], run[j, 2], run[j, 3] = np.inf, -np.inf, 0.0, 0.0
    piece = per[j, 5]
    per[j, 0] += 1
    kp[piece, j] += 1
    if flag[j] > 0.0:
        per[j, 1] += 1
        per[j, 2] += 1
        per[j, 3] = max(per[j, 3], per[j, 2])
        kb[piece, j] += 1
    else:
        per[j, 2] = 0


@njit(cache=True, error_model="numpy")
def _ramp_run(d, x, state, knots, knot_steps, block, knot_s, pos, samples, counts, stats, per, flag, kp, kb, kmin,
              kmax, call_steps, need, fk, fext, lost, run, flanks):
    """One _run call per block (a fundamental period, or the piece between knots), from ``pos``,
    the contact states in ``state`` (in place); returns the status: on MISSING pos holds the step to
    resume at and ``need`` the system needed; HANDED_BACK after ``call_steps`` steps, at a block start."""
    N = d.N
    nx = x.shape[0]
    M = d.cd.shape[0]
    q = d.torques.shape[1]
    poincare = np.empty((1, nx))
    cum = np.empty((1, nx))
    log_r = np.zeros(nx)
    no = np.zeros((0, 0))
    zero = np.int64(knot_steps - knot_steps)  # runtime values, not literals (one compiled _run)
    record = knot_steps > 0
    record_force = fext.shape[1] > 0
    wave = np.empty((d.harm.shape[0], 2))
    err = np.empty((M, 2))
    done = 0
    while pos[0] < knots.shape[0] - 1:
        if done >= call_steps:
            return HANDED_BACK
        kn, off = pos[0], pos[1]
        steps = min(block, knot_steps - off)
        n0 = np.int64(kn) * knot_steps + off
        if pos[2] == 0:  # a block starts: the ramp restarts (τ = 0) at its torques
            for c in range(q):
                d.torques[TQ_RATE, c] = (knots[kn + 1, c] - knots[kn, c]) / knot_s
                d.torques[TQ_T, c] = knots[kn, c] + (knots[kn + 1, c] - knots[kn, c]) * (off / knot_steps)
            for slot in range(d.modes.shape[0]):
                d.modes[slot, d.modes.shape[1] - 1] = 0
            for j in range(M):
                stats[j, 4], stats[j, 5], stats[j, 6] = 0.0, 0.0, 0.0
                stats[j, 2], stats[j, 3] = np.inf, -np.inf
        status, i = _run(d, x, n0, state, steps + zero, pos[2], no, log_r, zero, record, samples, poincare, cum,
                         stats, need)
        if status != OK:
            pos[2] = i
            return status
        for i in range(steps):
            k = n0 + i
            if record_force:
                if d.tabulated:   # the mesh errors only (the harmonics' phases are not needed here)
                    for j in range(M):
                        err[j, 0], err[j, 1] = d.err[k % N, j, 0], d.err[k % N, j, 1]
                else:
                    _phases(d, k % N, wave, err)
            for j in range(M):
                region = np.int64(samples[i, nx + M + j])
                counts[j, region] += 1.0
                P = d.mesh_i[j, PERIODS]
                if per[j, 4] < 0 or k * P >= (per[j, 4] + 1) * N:  # mesh j's next period begins
                    _close_period(per, flag, kp, kb, j, fext, lost, run, flanks)
                    per[j, 4], per[j, 5], flag[j] = (k * P) // N, kn, 0.0
                flag[j] = max(flag[j], samples[i, nx + j])
                run[j, 3] = max(run[j, 3], samples[i, nx + 2 * M + j])
                if record_force:
                    f = _mesh_force(d, fk, j, samples[i], err[j, 0], err[j, 1], (k * P) % N)
                    run[j, 0], run[j, 1] = min(run[j, 0], f), max(run[j, 1], f)
                    if region != DRIVE:
                        run[j, 2] = 1.0
        for j in range(M):
            kmin[kn, j] = min(kmin[kn, j], stats[j, 2])
            kmax[kn, j] = max(kmax[kn, j], stats[j, 3])
        pos[2] = 0
        done += steps
        pos[1] = off + steps
        if pos[1] == knot_steps:
            pos[0] += 1
            pos[1] = 0
    for j in range(M):
        _close_period(per, flag, kp, kb, j, fext, lost, run, flanks)
        per[j, 4] = -1
    return OK


@njit(cache=True, error_model="numpy", inline="always")
def _mesh_force(d, fk, j, x, e, ed, phase_num):
    """Mesh j's total force k_m(t) f(δ) + c δ̇ at state x (its first nx entries), δ = c_d·x − e, at the
    integer phase p_j k mod N of its wave (gearstudy.gearbox.model.mesh_forces_N, compiled)."""
    delta = -e
    rate = -ed
    for a in range(d.cd.shape[1]):
        delta += d.cd[j, a] * x[a]
        rate += d.cv[j, a] * x[a]
    b = d.mesh[j, BACKLASH]
    k = fk[j, FK_KM] * fk[j, FK_TWO]
    if d.mesh_i[j, WAVED]:
        frac = phase_num / d.N - fk[j, FK_LAG]
        frac -= math.floor(frac)
        if frac >= d.mesh[j, SWITCH]:
            k = fk[j, FK_KM] * fk[j, FK_ONE]
    spring = k * (delta - b) if delta > b else (k * (delta + b) if delta < -b else 0.0)
    damping = fk[j, FK_CM] if (fk[j, FK_CONTACT] == 0.0 or abs(delta) > b) else 0.0
    return spring + damping * rate

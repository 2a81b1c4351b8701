"""A gear train (or the paper's pair, eq. (6)) as a piecewise-linear system with harmonic forcing.

Each mesh j has three contact states ("region": back flank δ_j < −b_j, free |δ_j| ≤ b_j, drive
flank δ_j > b_j) and, with the mesh-stiffness wave, two stages (two tooth pairs, then one).  A
combination of them is one linear system

    ẋ = A x + g + Re Σ_h ĝ_h e^{i p_h ω0 t},

p_h the distinct forcing harmonics of the fundamental ω0 = 2π/T0 (each mesh's p_j, and n·p_j for
its transmission-error harmonics n ≥ 2, ``te_harmonics``), so the exact solution is a particular
part plus a matrix exponential.  A system is named by its *contact code*
Σ_j state_j·3^j and its *stage code* Σ_j stage_j·2^j (the pair: code = region).

The state (``System.kind``):

* ``grounded`` (some shaft spring to ground): x = [q, q̇], as in eq. (6);
* ``free`` (no spring to ground: a rigid-body rotation u with K u = 0, c_j·u = 0): its angle
  never feeds back and is dropped: x = [y, q̇], y = P q the elastic coordinates (the meshes'
  c_j·q first; for the pair y = rb1·θ1 − rb2·θ2);
* ``free-sdof`` (also no damper acts on u): x = [y, ẏ]; the pair becomes the classic
  single-degree-of-freedom gear pair m_e δ̈ + c_m δ̇ + k_m f(δ) = F_m − m_e ë, 1/m_e = rb1²/I1 + rb2²/I2.

In every kind x = T [q; q̇] with a constant T, and A_x = T A_full S (S T = identity on what is
kept): the full system's matrices reduce exactly.  Angles are reported in the frame of the last
body (the pair: θ2 = 0).

The mesh-stiffness wave (``km_var`` > 0): with mesh phase s = (ω_j t mod 2π)/2π the stiffness is
k_m(1 + km_var·(2 − ε)) for s < ε − 1 (two tooth pairs) and k_m(1 − km_var·(ε − 1)) after (one
pair); its mean is k_m.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import typing

import numpy as np

from gearstudy.core.lazy import cached_property
from gearstudy.gearbox.train import Train, as_train

BACK, FREE, DRIVE = 0, 1, 2
REGIONS = (BACK, FREE, DRIVE)
PAIR_STATE_NAMES = {"grounded": ("θ1", "θ2", "θ̇1", "θ̇2"), "free": ("y", "θ̇1", "θ̇2"), "free-sdof": ("y", "ẏ")}
STATE_NAMES = PAIR_STATE_NAMES
_NULL_RTOL = 1e-10  # singular values below this fraction of the largest span the rigid-body modes


# ---------------------------------------------------------------- the linear structure of a train

class Structure(typing.NamedTuple):
    """The model↔kernel contract: the arrays :func:`assemble_region` builds the system of every
    contact region and stiffness stage from (after its ``code`` and ``stage``), in its argument order.

    n bodies, M meshes, H distinct forcing harmonics, K te_harmonics terms, nx integrated states.

    Attributes
    ----------
    inv_m : numpy.ndarray
        (n,) 1/inertia of each body (1/(kg·m²)).
    K0, C0 : numpy.ndarray
        (n, n) the shafts' stiffness (N·m/rad) and damping (N·m·s/rad).
    lines : numpy.ndarray
        (M, n) each mesh's line of action c_j (m).
    km : numpy.ndarray
        (M,) mean mesh stiffness (N/m).
    cm : numpy.ndarray
        (M,) mesh damping in contact (N·s/m).
    cm_free : numpy.ndarray
        (M,) mesh damping across the gap (cm or 0).
    factors : numpy.ndarray
        (M, 2) k_m multipliers of the two stiffness stages.
    b : numpy.ndarray
        (M,) backlash (m).
    em : numpy.ndarray
        (M,) mean transmission error (m).
    er_c : numpy.ndarray
        (M,) complex transmission-error amplitude e_r e^{iφ} (m).
    mesh_h : numpy.ndarray
        (M,) index of each mesh's forcing harmonic.
    omega_h : numpy.ndarray
        (H,) angular frequency of each harmonic (rad/s).
    te_mesh : numpy.ndarray
        (K,) the mesh of each te_harmonics term.
    te_c : numpy.ndarray
        (K,) its complex amplitude (m).
    te_h : numpy.ndarray
        (K,) its harmonic index.
    torque : numpy.ndarray
        (n,) applied torques (N·m).
    T : numpy.ndarray
        (nx, 2n) reduction to the integrated state.
    S : numpy.ndarray
        (2n, nx) back from it.
    identity : bool
        T, S are the identity (a grounded train).
    """

    inv_m: np.ndarray       # (n,) 1/inertia of each body
    K0: np.ndarray          # (n, n) the shafts' stiffness
    C0: np.ndarray          # (n, n) the shafts' damping
    lines: np.ndarray       # (M, n) each mesh's line of action c_j
    km: np.ndarray          # (M,) mean mesh stiffness
    cm: np.ndarray          # (M,) mesh damping in contact
    cm_free: np.ndarray     # (M,) mesh damping across the gap (cm or 0)
    factors: np.ndarray     # (M, 2) k_m multipliers of the two stiffness stages
    b: np.ndarray           # (M,) backlash
    em: np.ndarray          # (M,) mean transmission error
    er_c: np.ndarray        # (M,) complex transmission-error amplitude e_r e^{iφ}
    mesh_h: np.ndarray      # (M,) index of each mesh's forcing harmonic
    omega_h: np.ndarray     # (H,) angular frequency of each harmonic (rad/s)
    te_mesh: np.ndarray     # (K,) the mesh of each te_harmonics term
    te_c: np.ndarray        # (K,) its complex amplitude
    te_h: np.ndarray        # (K,) its harmonic index
    torque: np.ndarray      # (n,) applied torques
    T: np.ndarray           # (nx, 2n) reduction to the integrated state
    S: np.ndarray           # (2n, nx) back from it
    identity: bool          # T, S are the identity (a grounded train)


@dataclasses.dataclass(frozen=True, eq=False)
class System:
    """A train reduced to the state the kernel integrates, with its meshes as arrays.

    Matrices per body (n) and per mesh (M); the integrated state has nx components. Built (and cached)
    by :func:`as_system` from a GearPair or a Train; the kinds of state are in the module docstring.

    Attributes
    ----------
    train : Train
        The train (a pair: its two-body train).
    kind : {"grounded", "free", "free-sdof"}
        The state integrated: [q, q̇]; [y, q̇] without the rigid-body angle; [y, ẏ] when also no
        damper acts on the rigid-body motion.
    T : numpy.ndarray
        (nx, 2n): x = T [q; q̇].
    S : numpy.ndarray
        (2n, nx): [q; q̇] = S x up to the dropped rigid-body motion.
    rigid : numpy.ndarray
        (n, d): rigid-body modes (d = 0 when grounded).
    cd : numpy.ndarray
        (M, nx): δ_j = cd_j·x − e_j (m).
    cv : numpy.ndarray
        (M, nx): δ̇_j = cv_j·x − ė_j (m/s).
    harmonics : numpy.ndarray
        (H,) distinct forcing harmonics p_h of the fundamental, sorted.
    mesh_harmonic : numpy.ndarray
        (M,) index h of each mesh's harmonic p_j.
    te_harmonic : numpy.ndarray
        (K,) index h of each te_harmonics term's n·p_j (mesh_arrays["te_mesh"]).
    omega0 : float
        Fundamental angular frequency 2π/T0 (rad/s).

    Examples
    --------
    >>> from gearstudy import GearPair
    >>> from gearstudy.gearbox.model import as_system
    >>> s = as_system(GearPair(kt1=0.0, kt2=0.0))      # doctest: +SKIP
    >>> s.kind, s.state_names()                         # doctest: +SKIP
    ('free', ('y', 'θ̇1', 'θ̇2'))
    """

    train: Train
    kind: str               # grounded | free | free-sdof
    T: np.ndarray           # (nx, 2n): x = T [q; q̇]
    S: np.ndarray           # (2n, nx): [q; q̇] = S x up to the dropped rigid-body motion
    rigid: np.ndarray       # (n, d): rigid-body modes (d = 0 when grounded)
    cd: np.ndarray          # (M, nx): δ_j = cd_j·x − e_j
    cv: np.ndarray          # (M, nx): δ̇_j = cv_j·x − ė_j
    harmonics: np.ndarray   # (H,) distinct forcing harmonics p_h of the fundamental, sorted
    mesh_harmonic: np.ndarray  # (M,) index h of each mesh's harmonic p_j
    te_harmonic: np.ndarray    # (K,) index h of each te_harmonics term's n·p_j (mesh_arrays["te_mesh"])
    omega0: float           # fundamental angular frequency 2π/T0 (rad/s)

    @property
    def n_meshes(self) -> int:
        """M, the number of meshes."""
        return len(self.train.meshes)

    @property
    def nx(self) -> int:
        """The number of integrated state components."""
        return self.T.shape[0]

    @cached_property
    def mesh_arrays(self) -> dict:
        """Per-mesh parameters as arrays (the kernel's and the assembly's inputs)."""
        ms = self.train.meshes
        always = self.train.mesh_damping == "always"
        # one contiguous row per parameter: column slices of a train's table would give the compiled
        # functions non-contiguous arrays, and compile them a second time for that layout
        v = np.ascontiguousarray(np.array([(m.km, m.cm, m.cm if always else 0.0, m.backlash_m, m.em, m.er, m.phi,
                                            m.km_var, m.contact_ratio) for m in ms], dtype=float).T)
        km_var, eps = v[7], v[8]
        waved = km_var > 0.0
        factors = np.ones((len(ms), 2))  # k_m multipliers: two tooth pairs, one pair (see Mesh.stiffness_factors)
        if waved.any():
            factors[waved, 0] = 1.0 + km_var[waved] * (2.0 - eps[waved])
            factors[waved, 1] = 1.0 - km_var[waved] * (eps[waved] - 1.0)
        # the transmission-error harmonics n ≥ 2 as K terms (mesh by mesh, order by order): their mesh,
        # amplitude, phase and periods n·p_j in T0
        terms = [(j, a, ph) for j, m in enumerate(ms) for _, a, ph in m.te_harmonics]
        te_mesh = np.array([t[0] for t in terms], dtype=np.int64)
        te_amplitude = np.array([t[1] for t in terms], dtype=float)
        amplitude = v[5].copy()  # er + Σ e_n: the error's amplitude bound, the scale of δ's rounding
        np.add.at(amplitude, te_mesh, te_amplitude)
        smooth = np.array([m.smooth for m in ms], dtype=bool)   # the smooth wave of km_harmonics
        return {"km": v[0], "cm": v[1], "cm_free": v[2], "factors": factors, "smooth": smooth, "b": v[3], "em": v[4],
                "er": v[5], "phi": v[6], "waved": waved, "switch": eps - 1.0,
                "lag": np.array([m.km_lag for m in ms], dtype=float),
                "p": np.array(self.train.harmonics, dtype=np.int64), "amplitude": amplitude,
                "te_mesh": te_mesh, "te_amplitude": te_amplitude, "te_phase": np.array([t[2] for t in terms], dtype=float),
                "te_p": np.array(_te_periods(self.train), dtype=np.int64)}

    @property
    def contact_damping(self) -> bool:
        """The mesh damping acts in contact only (``mesh_damping: contact``)."""
        return self.train.mesh_damping == "contact"

    @cached_property
    def structure(self) -> Structure:
        """The arrays the compiled assembly builds every region's system from (:func:`assemble_region`)."""
        t, a = self.train, self.mesh_arrays
        return Structure(1.0 / t.inertia, t.stiffness, t.damping, t.lines, a["km"], a["cm"], a["cm_free"], a["factors"],
                         a["b"], a["em"], a["er"] * np.exp(1j * a["phi"]), self.mesh_harmonic,
                         self.harmonics * self.omega0, a["te_mesh"], a["te_amplitude"] * np.exp(1j * a["te_phase"]),
                         self.te_harmonic, t.torque, self.T, self.S, self.kind == "grounded")

    @cached_property
    def state_scale_m(self) -> np.ndarray:
        """Per-component factors from a state difference to metres on the lines of action (:func:`state_scale_m`)."""
        return _state_scale_m(self)

    @cached_property
    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies with every mesh in contact at the mean stiffness (Hz, ascending)."""
        return natural_frequencies_hz(self.train)

    def state_names(self) -> tuple[str, ...]:
        """Names of the integrated state's components.

        Returns
        -------
        tuple of str
            A pair: ``("θ1", "θ2", "θ̇1", "θ̇2")``, ``("y", "θ̇1", "θ̇2")`` or ``("y", "ẏ")`` by kind; a
            train: ``θ[body]`` and ``θ̇[body]``, or elastic coordinates ``y1`` … (and ``ẏ1`` …).
        """
        if self.train.source == "gear pair":
            return PAIR_STATE_NAMES[self.kind]
        bodies = self.train.body_names
        angles = [f"θ[{b}]" for b in bodies] if self.kind == "grounded" else [f"y{i + 1}" for i in range(
            len(bodies) - self.rigid.shape[1])]
        rates = [f"θ̇[{b}]" for b in bodies] if self.kind != "free-sdof" else [f"ẏ{i + 1}" for i in range(len(angles))]
        return tuple(angles + rates)


@functools.lru_cache(maxsize=4096)
def system_of(train: Train) -> System:
    """The System of a train (cached: a grid asks again for the same train).

    Parameters
    ----------
    train : Train

    Returns
    -------
    System
    """
    grounded = train.grounded
    springs = () if grounded else tuple((train.index[s.a], train.index[s.b]) for s in train.shafts
                                        if s.b != "ground" and s.k > 0.0)
    kind, T, S, Z, cd, cv = _reduction(train.lines.tobytes(), train.lines.shape, train.stiffness.tobytes(),
                                       train.damping.tobytes(), grounded, springs)
    harmonics, mesh_harmonic, te_harmonic = _harmonic_index(train.harmonics, _te_periods(train))
    return System(train=train, kind=kind, T=T, S=S, rigid=Z, cd=cd, cv=cv, harmonics=harmonics,
                  mesh_harmonic=mesh_harmonic, te_harmonic=te_harmonic, omega0=2.0 * math.pi * train.fundamental_hz)


def _te_periods(train: Train) -> tuple[int, ...]:
    """n·p_j of every te_harmonics term (mesh by mesh, order by order): its periods in T0."""
    return tuple(n * p for m, p in zip(train.meshes, train.harmonics) for n, _, _ in m.te_harmonics)


@functools.lru_cache(maxsize=256)
def _harmonic_index(periods, te_periods=()):
    """(distinct harmonics of the meshes and their te_harmonics, sorted; the index of each mesh's;
    the index of each te_harmonics term's), read-only: shared between systems."""
    p, pt = np.array(periods, dtype=np.int64), np.array(te_periods, dtype=np.int64)
    harmonics = np.unique(np.concatenate([p, pt]))
    index = np.searchsorted(harmonics, p).astype(np.int64)
    te_index = np.searchsorted(harmonics, pt).astype(np.int64)
    harmonics.flags.writeable = index.flags.writeable = te_index.flags.writeable = False
    return harmonics, index, te_index


@functools.lru_cache(maxsize=256)  # by structure: a grid over backlash and mesh damping shares it
def _reduction(lines_bytes, shape, K_bytes, C_bytes, grounded, springs):
    """(kind, T, S, rigid modes, cd, cv) from the lines of action, the shaft stiffness and damping
    (springs: the body pairs joined by a shaft spring)."""
    L = np.frombuffer(lines_bytes).reshape(shape)
    n = shape[1]
    K = np.frombuffer(K_bytes).reshape(n, n)
    C = np.frombuffer(C_bytes).reshape(n, n)
    if grounded:  # a connected train with a spring to ground has no rigid-body mode
        Z = np.zeros((n, 0))
    else:
        _, sv, Vt = np.linalg.svd(np.vstack([K, L]))
        Z = Vt[int(np.sum(sv > _NULL_RTOL * sv.max())):].T  # rigid-body modes
    if Z.shape[1] == 0:
        T = np.eye(2 * n)
        return "grounded", T, T.copy(), Z, np.hstack([L, np.zeros_like(L)]), np.hstack([np.zeros_like(L), L])
    P = _elastic_rows(L, springs, Z)
    Q = P.T @ np.linalg.inv(P @ P.T)
    m = P.shape[0]
    rate_free = np.abs(C @ Z).max() <= _NULL_RTOL * max(np.abs(C).max(), 1.0)
    R = P if rate_free else np.eye(n)
    Rinv = Q if rate_free else np.eye(n)
    T = np.zeros((m + R.shape[0], 2 * n))
    T[:m, :n] = P
    T[m:, n:] = R
    S = np.zeros((2 * n, m + R.shape[0]))
    S[:n, :m] = Q
    S[n:, m:] = Rinv
    cd = np.hstack([L @ Q, np.zeros((len(L), R.shape[0]))])
    cv = np.hstack([np.zeros((len(L), m)), L @ Rinv])
    return "free-sdof" if rate_free else "free", T, S, Z, _clean(cd), _clean(cv)


def _clean(a: np.ndarray) -> np.ndarray:
    """Exact zeros where rounding left 1e-17s (the pair's reduced vectors are then exactly [1, 0, 0])."""
    a = a.copy()
    a[np.abs(a) < 1e-14 * max(np.abs(a).max(), 1e-300)] = 0.0
    return a


def _elastic_rows(L: np.ndarray, springs, Z: np.ndarray) -> np.ndarray:
    """Rows P spanning the complement of the rigid-body modes Z: the meshes' lines first, then the
    springs between bodies, then unit vectors (projected), each kept if it raises the rank."""
    n = L.shape[1]
    candidates = [row for row in L]
    for a, b in springs:
        row = np.zeros(n)
        row[a], row[b] = 1.0, -1.0
        candidates.append(row)
    candidates += [np.eye(n)[i] - Z @ (Z.T @ np.eye(n)[i]) for i in range(n)]
    rows = []
    for row in candidates:
        trial = np.array(rows + [row])
        if np.linalg.matrix_rank(trial, tol=1e-10 * np.abs(trial).max()) == len(rows) + 1:
            rows.append(row)
        if len(rows) == n - Z.shape[1]:
            break
    P = np.array(rows)
    if np.abs(P @ Z).max() > 1e-9 * np.abs(P).max():
        P = P - (P @ Z) @ Z.T
    return P


def as_system(obj) -> System:
    """A System from a GearPair, a Train or a System.

    Parameters
    ----------
    obj : GearPair, Train or System

    Returns
    -------
    System
        ``obj`` itself if it is one; else the (cached) system of its train.
    """
    return obj if isinstance(obj, System) else system_of(as_train(obj))


# ---------------------------------------------------------------- the linear systems

def contact_code(states) -> int:
    """Σ state_j·3^j: the contact code of per-mesh states.

    Parameters
    ----------
    states : iterable of int
        Per mesh: BACK (0, back flank δ < −b), FREE (1, |δ| ≤ b) or DRIVE (2, drive flank δ > b).

    Returns
    -------
    int
    """
    return int(sum(int(s) * 3**j for j, s in enumerate(states)))


def contact_states(code: int, n_meshes: int) -> list[int]:
    """The per-mesh states of a contact code (the inverse of :func:`contact_code`).

    Parameters
    ----------
    code : int
    n_meshes : int

    Returns
    -------
    list of int
        BACK (0), FREE (1) or DRIVE (2) per mesh.
    """
    return [(int(code) // 3**j) % 3 for j in range(n_meshes)]


def all_contact(system) -> int:
    """The contact code with every mesh on its drive flank.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.

    Returns
    -------
    int
    """
    return contact_code([DRIVE] * as_system(system).n_meshes)


def region_system(system, code: int, stage: int = 0):
    """(A, g, ĝ) of one linear system: contact code, stage code; ĝ has one row per harmonic.

    ẋ = A x + g + Re Σ_h ĝ_h e^{i p_h ω0 t} in that region.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    code : int
        Contact code Σ_j state_j·3^j.
    stage : int
        Stage code Σ_j stage_j·2^j (0: two tooth pairs, 1: one pair of mesh j's stiffness wave).

    Returns
    -------
    A : numpy.ndarray
        (nx, nx).
    g : numpy.ndarray
        (nx,) constant forcing.
    g_hat : numpy.ndarray
        (H, nx) complex amplitudes of the harmonic forcing.
    """
    s = as_system(system)
    return assemble(s, code, stage)


def assemble(s: System, code: int, stage: int):
    """(A, g, ĝ) of the region ``code`` (contact states) and ``stage`` (stiffness-wave stages) of ``s``.

    Parameters
    ----------
    s : System
    code : int
        Contact code Σ_j state_j·3^j.
    stage : int
        Stage code Σ_j stage_j·2^j (:func:`region_system`).

    Returns
    -------
    tuple of numpy.ndarray
        (A, g, ĝ) as :func:`region_system`.
    """
    return assemble_region(np.array(contact_states(code, s.n_meshes), dtype=np.int64), int(stage), *s.structure)


def _njit_on_first_call(**options):
    """numba's njit, applied on the first call: importing gearstudy.gearbox.model (the Snakefile does, for
    the natural frequencies that size the speed axis) then does not import numba."""
    def decorate(fn):
        compiled = None

        @functools.wraps(fn)
        def call(*args):
            nonlocal compiled
            if compiled is None:
                from numba import njit

                compiled = njit(**options)(fn)
            return compiled(*args)

        return call

    return decorate


@_njit_on_first_call(cache=True, error_model="numpy")  # compiled: built for every visited system of every case
def assemble_region(states, stage, inv_m, K0, C0, lines, km, cm, cm_free, factors, b, em, er_c, mesh_h, omega_h,
                    te_mesh, te_c, te_h, torque, T, S, identity):
    """The linear system of one contact region and stiffness stage, from a :class:`Structure`.

    K = K_shafts + Σ k_j c_j c_jᵀ, C = C_shafts + Σ d_j c_j c_jᵀ (k_j = 0 and d_j = c_m or 0 in the
    gap), forcing f = T + Σ c_j (k_j (e_m + σ_j b) + k_j ẽ_j + d_j ė_j) with σ = −1, 0, +1 (back, free,
    drive) and e_j − e_m = Re(−i e_r e^{i(ω_j t + φ)}), ė_j = Re(ω_j e_r e^{i(ω_j t + φ)}), each
    te_harmonics term (mesh te_mesh, amplitude·e^{iφ_n} te_c, harmonic te_h) alike at its n ω_j; the
    full system ẋ = [[0, I], [−M⁻¹K, −M⁻¹C]] x + [0, M⁻¹f] reduced by T, S.

    numba-compiled on the first call (``cache=True``), so importing this module does not import numba.

    Parameters
    ----------
    states : numpy.ndarray
        (M,) int64 contact state of every mesh (BACK, FREE, DRIVE): any number of meshes.
    stage : int
        Stage code Σ_j stage_j·2^j.
    inv_m, K0, C0, lines, km, cm, cm_free, factors, b, em : numpy.ndarray
        Fields of :class:`Structure`, in its order (``assemble_region(states, stage, *system.structure)``).
    er_c, mesh_h, omega_h, te_mesh, te_c, te_h, torque, T, S : numpy.ndarray
        The rest of its fields.
    identity : bool
        T, S are the identity: the full system is returned as it is.

    Returns
    -------
    A : numpy.ndarray
        (nx, nx).
    g : numpy.ndarray
        (nx,).
    g_hat : numpy.ndarray
        (H, nx), complex.
    """
    n = inv_m.shape[0]
    H = omega_h.shape[0]
    K = K0.copy()
    C = C0.copy()
    f0 = torque.copy()
    fh = np.zeros((H, n), dtype=np.complex128)
    k_mesh = np.empty(lines.shape[0])
    d_mesh = np.empty(lines.shape[0])
    for j in range(lines.shape[0]):
        state = states[j]
        one_pair = (stage >> j) & 1
        k = 0.0 if state == 1 else km[j] * factors[j, one_pair]
        d = cm_free[j] if state == 1 else cm[j]
        h = mesh_h[j]
        k_mesh[j], d_mesh[j] = k, d
        forcing = k * (em[j] + (state - 1) * b[j])
        harmonic = er_c[j] * (d * omega_h[h] - 1j * k)
        for p in range(n):
            f0[p] += lines[j, p] * forcing
            fh[h, p] += lines[j, p] * harmonic
            for q in range(n):
                K[p, q] += k * lines[j, p] * lines[j, q]
                C[p, q] += d * lines[j, p] * lines[j, q]
    for t in range(te_mesh.shape[0]):
        j, h = te_mesh[t], te_h[t]
        harmonic = te_c[t] * (d_mesh[j] * omega_h[h] - 1j * k_mesh[j])
        for p in range(n):
            fh[h, p] += lines[j, p] * harmonic
    F = np.zeros((2 * n, 2 * n))
    g = np.zeros(2 * n)
    gh = np.zeros((H, 2 * n), dtype=np.complex128)
    for p in range(n):
        F[p, n + p] = 1.0
        for q in range(n):
            F[n + p, q] = -K[p, q] * inv_m[p]
            F[n + p, n + q] = -C[p, q] * inv_m[p]
        g[n + p] = f0[p] * inv_m[p]
        for h in range(H):
            gh[h, n + p] = fh[h, p] * inv_m[p]
    if identity:
        return F, g, gh
    nx = T.shape[0]
    TF = np.zeros((nx, 2 * n))
    for p in range(nx):
        for q in range(2 * n):
            if T[p, q] != 0.0:
                for r in range(2 * n):
                    TF[p, r] += T[p, q] * F[q, r]
    A = np.zeros((nx, nx))
    for p in range(nx):
        for r in range(2 * n):
            if TF[p, r] != 0.0:
                for q in range(nx):
                    A[p, q] += TF[p, r] * S[r, q]
    gr = np.zeros(nx)
    ghr = np.zeros((H, nx), dtype=np.complex128)
    for p in range(nx):
        for q in range(2 * n):
            gr[p] += T[p, q] * g[q]
            for h in range(H):
                ghr[h, p] += T[p, q] * gh[h, q]
    return A, gr, ghr


def zero_eigenvalues(states, stage, structure: Structure, flights: bool = False):
    """How many zero eigenvalues the integrated system of one region and stage has (with multiplicity).

    Decided on the full system's K and C (symmetric, positive semidefinite), not on A's eigenvalues:
    a free angle for every vector of null K, and its rate too where no damper acts on it (null K ∩
    null C: an undamped flight, a Jordan block), less the rigid-body angles (and rates, ``free-sdof``)
    the reduction drops. A's eigenvalues cannot tell a split defective zero (about √eps·|A|) from a
    slow damped rate (−2.2 1/s beside 3·10⁶ in a train on dampers).

    Parameters
    ----------
    states : numpy.ndarray
        (M,) int64 contact state of every mesh.
    stage : int
        Stage code Σ_j stage_j·2^j.
    structure : Structure
        The system's (:attr:`System.structure`).
    flights : bool
        Also return how many of them are undamped flights (Jordan blocks: dim null K ∩ null C, less
        the rigid-body rate the reduction drops).

    Returns
    -------
    int, or (int, int) with ``flights``
    """
    n = structure.inv_m.shape[0]
    eye = np.eye(2 * n)
    F = assemble_region(states, stage, *structure[:-3], eye, eye, True)[0]
    K = -F[n:, :n] / structure.inv_m[:, None]
    C = -F[n:, n:] / structure.inv_m[:, None]
    k, U = np.linalg.eigh((K + K.T) / 2)
    null = U[:, np.abs(k) <= _NULL_RTOL * max(np.abs(k).max(), 1.0)]
    c_scale = max(np.abs(np.linalg.eigvalsh((C + C.T) / 2)).max(), 1.0)
    c, W = np.linalg.eigh(null.T @ ((C + C.T) / 2) @ null) if null.shape[1] else (np.zeros(0), np.zeros((0, 0)))
    free = np.abs(c) <= _NULL_RTOL * c_scale
    undamped = int(np.sum(free))
    total = null.shape[1] + undamped - (2 * n - structure.T.shape[0])
    if not flights:
        return total
    # a Jordan block wherever an undamped direction keeps its angle in the integrated state (the
    # reduction drops the rigid-body angle: its rate, if undamped, is a simple zero)
    angles = structure.T[:, :n] @ (null @ W[:, free])
    return total, (int(np.linalg.matrix_rank(angles, tol=1e-8 * max(np.abs(angles).max(), 1.0))) if undamped else 0)


def region_systems(pair):
    """(A, g, ĝ) of every linear system of a *single-mesh* system, stacked: index stage·3 + region.

    Parameters
    ----------
    pair : GearPair, Train or System
        One mesh, one forcing harmonic (no te_harmonics).

    Returns
    -------
    tuple of numpy.ndarray
        A (S, nx, nx), g (S, nx), ĝ (S, nx) with S = 3 regions × 1 or 2 stages.

    Raises
    ------
    ValueError
        More than one mesh or more than one harmonic.
    """
    s = as_system(pair)
    if s.n_meshes != 1 or len(s.harmonics) != 1:  # te_harmonics: more forcing rows than the one stacked
        raise ValueError("region_systems stacks the systems of one mesh with one harmonic: use region_system(system, "
                         "code, stage)")
    stages = 2 if s.mesh_arrays["waved"][0] else 1
    parts = [assemble(s, r, st) for st in range(stages) for r in REGIONS]
    return (np.array([p[0] for p in parts]), np.array([p[1] for p in parts]),
            np.array([p[2][0] for p in parts]))


# ---------------------------------------------------------------- states, meshes and equilibria

def region_of(delta_m: float, backlash_m: float) -> int:
    """The contact region of a deflection: DRIVE (δ > b), BACK (δ < −b) or FREE.

    Parameters
    ----------
    delta_m : float
        δ (m).
    backlash_m : float
        b (m).

    Returns
    -------
    int
        BACK (0), FREE (1) or DRIVE (2).
    """
    if delta_m > backlash_m:
        return DRIVE
    if delta_m < -backlash_m:
        return BACK
    return FREE


def dead_zone(delta_m, backlash_m):
    """f(δ) of eq. (5): δ − b above b, 0 within ±b, δ + b below −b.

    Parameters
    ----------
    delta_m : float or array_like
        δ (m).
    backlash_m : float or array_like
        b (m), broadcast against ``delta_m``.

    Returns
    -------
    numpy.ndarray
        f(δ) (m).
    """
    delta_m = np.asarray(delta_m, dtype=float)
    return delta_m - np.minimum(np.maximum(delta_m, -backlash_m), backlash_m)


def mesh_errors(system, t_s):
    """e_j(t) and ė_j(t) of every mesh: arrays (…, M).

    e_j = e_m + e_r sin(p_j ω0 t + φ_j) plus its te_harmonics terms.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    t_s : float or array_like
        Times (s).

    Returns
    -------
    e : numpy.ndarray
        (…, M) transmission errors (m).
    edot : numpy.ndarray
        (…, M) their rates (m/s).
    """
    s = as_system(system)
    return _errors_at_angles(s, lambda p: np.multiply.outer(np.asarray(t_s, dtype=float), p * s.omega0))


def mesh_errors_at_steps(system, k, N: int):
    """e_j and ė_j, arrays (…, M), at the sample instants t = k·T0/N (k integers).

    From the kernel's exact integer phases 2π (p·k mod N)/N: the same values the kernel uses, however
    long the run.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    k : int or array_like of int
        Sample indices.
    N : int
        Samples per fundamental period T0.

    Returns
    -------
    e : numpy.ndarray
        (…, M) transmission errors (m).
    edot : numpy.ndarray
        (…, M) their rates (m/s).
    """
    s = as_system(system)
    k = np.asarray(k, dtype=np.int64)
    return _errors_at_angles(s, lambda p: 2.0 * math.pi * (np.multiply.outer(k, p) % N) / N)


def _errors_at_angles(s: System, angle):
    """e_j, ė_j from angle(periods in T0) = the harmonic angles (…, len(periods)): e_m + e_r sin(p_j ω0 t + φ_j)
    plus the te_harmonics terms e_n sin(n p_j ω0 t + φ_n) of each mesh."""
    a = s.mesh_arrays
    w = a["p"] * s.omega0
    phase = angle(a["p"]) + a["phi"]
    e, edot = a["em"] + a["er"] * np.sin(phase), a["er"] * w * np.cos(phase)
    if len(a["te_mesh"]):
        to_mesh = np.zeros((len(a["te_mesh"]), len(w)))
        to_mesh[np.arange(len(a["te_mesh"])), a["te_mesh"]] = 1.0
        phase = angle(a["te_p"]) + a["te_phase"]
        e = e + (a["te_amplitude"] * np.sin(phase)) @ to_mesh
        edot = edot + (a["te_amplitude"] * a["te_p"] * s.omega0 * np.cos(phase)) @ to_mesh
    return e, edot


def mesh_error(pair, t_s):
    """e(t) and ė(t) of eq. (3) (a single-mesh system).

    Parameters
    ----------
    pair : GearPair, Train or System
    t_s : float or array_like
        Times (s).

    Returns
    -------
    e : numpy.ndarray
        Shaped as ``t_s`` (m).
    edot : numpy.ndarray
        Shaped as ``t_s`` (m/s).
    """
    e, edot = mesh_errors(pair, t_s)
    return e[..., 0], edot[..., 0]


def contact_code_of(system, x, t_s: float = 0.0) -> int:
    """The contact code of the state x at time t.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    x : array_like
        (nx,) integrated state.
    t_s : float
        Time (s), for the transmission errors.

    Returns
    -------
    int
    """
    s = as_system(system)
    e, _ = mesh_errors(s, t_s)
    d = s.cd @ np.asarray(x, dtype=float) - e
    return contact_code([region_of(float(dj), float(bj)) for dj, bj in zip(d, s.mesh_arrays["b"])])


def stiffness_factors(pair) -> np.ndarray:
    """k_m multipliers of the stages of the mesh-stiffness wave ([1] without it; mesh 0).

    Parameters
    ----------
    pair : GearPair or Train

    Returns
    -------
    numpy.ndarray
        [1 + km_var(2 − ε), 1 − km_var(ε − 1)], or [1].
    """
    return np.array(as_train(pair).meshes[0].stiffness_factors())


def stage_switch_fraction(pair) -> float:
    """Mesh-period fraction at which two tooth pairs hand over to one (ε − 1; mesh 0).

    Parameters
    ----------
    pair : GearPair or Train

    Returns
    -------
    float
    """
    return as_train(pair).meshes[0].contact_ratio - 1.0


def mesh_stiffnesses_N_m(system, t_s) -> np.ndarray:
    """k_m,j(t) (N/m) of every mesh.

    Constant, the rectangular wave phase-locked to the mesh (lagged by ``km_lag``), or the smooth
    wave of its km_harmonics.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    t_s : float or array_like
        Times (s).

    Returns
    -------
    numpy.ndarray
        (…, M) in N/m.
    """
    s = as_system(system)
    a = s.mesh_arrays
    t_s = np.asarray(t_s, dtype=float)
    phase = np.multiply.outer(t_s, a["p"] * s.omega0 / (2 * math.pi))   # mesh periods
    frac = np.mod(phase - a["lag"], 1.0)
    one_pair = a["waved"] & (frac >= a["switch"])
    k = a["km"] * np.where(one_pair, a["factors"][:, 1], a["factors"][:, 0])
    for j in np.flatnonzero(a["smooth"]):
        k[..., j] = a["km"][j] * s.train.meshes[j].stiffness_factor(phase[..., j])
    return k


def mesh_stiffness_N_m(pair, t_s) -> np.ndarray:
    """k_m(t) (N/m) of a single-mesh system (mesh 0 of :func:`mesh_stiffnesses_N_m`).

    Parameters
    ----------
    pair : GearPair, Train or System
    t_s : float or array_like
        Times (s).

    Returns
    -------
    numpy.ndarray
    """
    return mesh_stiffnesses_N_m(pair, t_s)[..., 0]


def contact_vector(system, mesh: int = 0) -> np.ndarray:
    """cd with δ = cd·x − e for one mesh.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    mesh : int
        The mesh's index.

    Returns
    -------
    numpy.ndarray
        (nx,), a copy.
    """
    return as_system(system).cd[mesh].copy()


def rate_vector(system, mesh: int = 0) -> np.ndarray:
    """cv with δ̇ = cv·x − ė for one mesh.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    mesh : int
        The mesh's index.

    Returns
    -------
    numpy.ndarray
        (nx,), a copy.
    """
    return as_system(system).cv[mesh].copy()


def state_kind(system) -> str:
    """The kind of the integrated state: ``"grounded"``, ``"free"`` or ``"free-sdof"`` (:class:`System`).

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.

    Returns
    -------
    str
    """
    return as_system(system).kind


def state_names(system) -> tuple[str, ...]:
    """Names of the integrated state's components (:meth:`System.state_names`).

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.

    Returns
    -------
    tuple of str
    """
    return as_system(system).state_names()


def effective_mass_kg(pair) -> float:
    """m_e with 1/m_e = rb1²/I1 + rb2²/I2 (the mass of the relative motion on the line of action).

    Parameters
    ----------
    pair : GearPair

    Returns
    -------
    float
        m_e in kg (19.26 kg for the paper's pair).
    """
    return 1.0 / (pair.rb1**2 / pair.I1 + pair.rb2**2 / pair.I2)


def static_equilibrium(system, tab=None, code: int | None = None) -> np.ndarray:
    """Rest state under the mean load (e = e_m) in the first stiffness stage.

    The region-consistent fixed point, found by moving each mesh to the state its δ is in (starting
    with every mesh on its drive flank). Free shafts: steady rigid rotation, the meshes deflected by
    the mean load.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    tab : object, optional
        The case's kernel tables, whose constant particular solutions are these rest states (built
        when missing).
    code : int, optional
        Start here (contact code) instead of every mesh in contact.

    Returns
    -------
    numpy.ndarray
        (nx,) rest state. If the iteration cycles (only exactly on a boundary), the last solution,
        which is then consistent.
    """
    s = as_system(system)
    b, em = s.mesh_arrays["b"].tolist(), s.mesh_arrays["em"]
    code = all_contact(s) if code is None else code
    seen = []
    while True:
        if tab is not None:
            rest, drift = tab.particular_rest(code)
        else:
            A, g, _ = assemble(s, code, 0)
            try:
                rest, drift = -np.linalg.solve(A, g), False
            except np.linalg.LinAlgError:  # free flight of free shafts: no rest state there
                rest, drift = -np.linalg.lstsq(A, g, rcond=None)[0], True
        new, power = 0, 1
        for delta, bj in zip((s.cd @ rest - em).tolist(), b):
            state = DRIVE if delta > bj else (BACK if delta < -bj else FREE)
            if drift and state == FREE:  # move a gap mesh towards the side its mean load pushes it
                state = DRIVE
            new += power * state
            power *= 3
        if new == code and not drift:
            return rest
        seen.append(code)
        if new in seen:
            return rest  # only reachable exactly on a boundary: this solution is then consistent
        code = new


def rhs(pair, t_s: float, x: np.ndarray) -> np.ndarray:
    """Plain right-hand side of eq. (6) on [θ1, θ2, θ̇1, θ̇2], for checks (the solver does not use it).

    Parameters
    ----------
    pair : GearPair
    t_s : float
        Time (s).
    x : numpy.ndarray
        [θ1, θ2, θ̇1, θ̇2] (rad, rad/s).

    Returns
    -------
    numpy.ndarray
        ẋ (rad/s, rad/s²).
    """
    e, e_dot = mesh_error(pair, t_s)
    delta = pair.rb1 * x[0] - pair.rb2 * x[1] - e
    region = region_of(delta, pair.backlash_m)
    damping = pair.cm if (pair.mesh_damping == "always" or region != FREE) else 0.0
    force = float(mesh_stiffness_N_m(pair, t_s)) * float(dead_zone(delta, pair.backlash_m)) + damping * (
        pair.rb1 * x[2] - pair.rb2 * x[3] - e_dot)
    return np.array([x[2], x[3],
                     (pair.T1 - pair.ct1 * x[2] - pair.kt1 * x[0] - pair.rb1 * force) / pair.I1,
                     (-pair.T2 - pair.ct2 * x[3] - pair.kt2 * x[1] + pair.rb2 * force) / pair.I2])


def natural_frequencies_hz(system, region: int = DRIVE) -> np.ndarray:
    """Undamped natural frequencies with every mesh in one contact state at the mean stiffness.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    region : int
        DRIVE (default: every mesh in contact at k_m) or FREE (every mesh apart, k_m = 0).

    Returns
    -------
    numpy.ndarray
        Hz, ascending; a rigid-body rotation gives 0 (the paper's pair: 52.3 and 196.3 Hz).
    """
    t = as_train(system) if not isinstance(system, System) else system.train
    km = np.array([m.km if region != FREE else 0.0 for m in t.meshes])
    return _natural_frequencies_hz(t.inertia.tobytes(), t.stiffness.tobytes(), t.lines.tobytes(), km.tobytes()).copy()


@functools.lru_cache(maxsize=256)  # a grid or a sweep asks again and again for the same few
def _natural_frequencies_hz(inertia, K0, lines, km):
    inv = 1.0 / np.sqrt(np.frombuffer(inertia))
    n = len(inv)
    k = np.frombuffer(km)
    L = np.frombuffer(lines).reshape(len(k), n)
    K = np.frombuffer(K0).reshape(n, n) + (L.T * k) @ L
    w2 = np.linalg.eigvalsh(K * inv[:, None] * inv[None, :])
    return np.sqrt(np.abs(w2)) / (2 * np.pi)


def body_radius_m(system) -> np.ndarray:
    """Per body: the largest base radius of its meshes (the global largest for a body without one).

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.

    Returns
    -------
    numpy.ndarray
        (n,) in m.
    """
    r = np.abs(as_system(system).train.lines).max(axis=0)
    return r if r.all() else np.where(r > 0.0, r, r.max())


def state_scale_m(system) -> np.ndarray:
    """Per-component factors that turn a state difference into metres on the lines of action.

    Rates over the fastest mesh's ω, so one tolerance in metres applies to the whole state.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.

    Returns
    -------
    numpy.ndarray
        (nx,), a copy.
    """
    return as_system(system).state_scale_m.copy()


def _state_scale_m(s: System) -> np.ndarray:
    w = float(s.mesh_arrays["p"].max()) * s.omega0  # the fastest mesh
    r = body_radius_m(s)
    if s.kind == "grounded":
        return np.concatenate([r, r / w])
    m = len(r) - s.rigid.shape[1]
    return np.concatenate([np.ones(m), r / w]) if s.kind == "free" else np.concatenate([np.ones(m), np.full(m, 1 / w)])


def body_states(system, states: np.ndarray):
    """(angles, rates) per body, arrays (samples, bodies), from integrated states (rows).

    Free shafts: in the frame that turns with the last body; with no damper on the rigid-body motion
    also the rates are relative to it.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    states : numpy.ndarray
        (samples, nx) or (nx,).

    Returns
    -------
    angles : numpy.ndarray
        (samples, n) in rad.
    rates : numpy.ndarray
        (samples, n) in rad/s.
    """
    s = as_system(system)
    states = np.atleast_2d(np.asarray(states, dtype=float))
    n = len(s.train.bodies)
    if s.kind == "grounded":  # the state is [q, q̇] itself
        return states[:, :n], states[:, n:]
    full = states @ s.S.T
    q, qd = full[:, :n], full[:, n:]
    if s.kind != "grounded":
        Z = s.rigid
        q = q - np.outer(q[:, -1] / Z[-1, 0], Z[:, 0]) if Z.shape[1] == 1 else q - (q @ Z) @ Z.T
        if s.kind == "free-sdof":
            qd = qd - np.outer(qd[:, -1] / Z[-1, 0], Z[:, 0]) if Z.shape[1] == 1 else qd - (qd @ Z) @ Z.T
    return q, qd


def angles_of(pair, states: np.ndarray) -> dict:
    """Named angle and rate columns of a pair's state array (rows: samples).

    Parameters
    ----------
    pair : GearPair or System
    states : numpy.ndarray
        (samples, nx).

    Returns
    -------
    dict
        ``theta1_rad``, ``theta2_rad``, ``dtheta1_rad_s``, ``dtheta2_rad_s`` (in the frame θ2 = 0 for
        free shafts).
    """
    q, qd = body_states(pair, states)
    return {"theta1_rad": q[:, 0].copy(), "theta2_rad": q[:, 1].copy(),
            "dtheta1_rad_s": qd[:, 0].copy(), "dtheta2_rad_s": qd[:, 1].copy()}


def mesh_forces_N(system, dte_m, dte_rate_m_s, t_s) -> np.ndarray:
    """Total mesh forces k_m,j(t) f(δ_j) + c δ̇_j along each line of action (N), arrays (…, M).

    c = c_m always, or only in contact with ``mesh_damping: contact``.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    dte_m : array_like
        (…, M) dynamic transmission errors δ_j (m).
    dte_rate_m_s : array_like
        (…, M) their rates (m/s).
    t_s : float or array_like
        Times (s), for the stiffness wave.

    Returns
    -------
    numpy.ndarray
        (…, M) in N.
    """
    s = as_system(system)
    a = s.mesh_arrays
    dte_m = np.asarray(dte_m, dtype=float)
    k = a["km"] if not (a["waved"].any() or a["smooth"].any()) else mesh_stiffnesses_N_m(s, t_s)
    spring = k * dead_zone(dte_m, a["b"])
    damping = a["cm"] if not s.contact_damping else a["cm"] * (np.abs(dte_m) > a["b"])
    return spring + damping * np.asarray(dte_rate_m_s, dtype=float)


def mesh_force_N(pair, dte_m, dte_rate_m_s, t_s) -> np.ndarray:
    """Total mesh force of a single-mesh system (N).

    Parameters
    ----------
    pair : GearPair, Train or System
    dte_m : array_like
        δ (m).
    dte_rate_m_s : array_like
        δ̇ (m/s).
    t_s : float or array_like
        Times (s).

    Returns
    -------
    numpy.ndarray
        Shaped as ``dte_m``, in N.
    """
    return mesh_forces_N(pair, np.asarray(dte_m, float)[..., None], np.asarray(dte_rate_m_s, float)[..., None],
                         t_s)[..., 0]


def stroboscopic_dtes(system, poincare: np.ndarray):
    """(δ_j, δ̇_j), arrays (points, M), at the stroboscopic instants t = j·T0 from the section states.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    poincare : numpy.ndarray
        Section states, (points, nx).

    Returns
    -------
    dte : numpy.ndarray
        (points, M) δ_j (m).
    dte_rate : numpy.ndarray
        (points, M) δ̇_j (m/s).
    """
    s = as_system(system)
    P = np.asarray(poincare, dtype=float).reshape(-1, s.nx)
    e, edot = mesh_errors(s, 0.0)
    return P @ s.cd.T - e, P @ s.cv.T - edot


def stroboscopic_dte(pair, poincare: np.ndarray):
    """(δ, δ̇) at the stroboscopic instants of a single-mesh system.

    Parameters
    ----------
    pair : GearPair, Train or System
    poincare : numpy.ndarray
        Section states, (points, nx).

    Returns
    -------
    dte : numpy.ndarray
        (points,) δ (m).
    dte_rate : numpy.ndarray
        (points,) δ̇ (m/s).
    """
    d, v = stroboscopic_dtes(pair, poincare)
    return d[:, 0], v[:, 0]


def trace_per_s(system, code: int | None = None) -> float:
    """Trace of A with every mesh in one contact state (default: all in contact).

    Of the state actually integrated (reduced for free shafts).  For the pair the code is the region.

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    code : int, optional
        Contact code (default: every mesh on its drive flank).

    Returns
    -------
    float
        In 1/s.
    """
    s = as_system(system)
    return float(np.trace(assemble(s, all_contact(s) if code is None else code, 0)[0]))


def mean_trace_per_s(system, contact_fraction) -> float:
    """The trace of A averaged over an orbit on which mesh j is in contact a fraction of the time.

    The sum the Lyapunov spectrum must equal. The trace is affine in each mesh's damping term, which
    acts in contact only with ``mesh_damping: contact`` (with "always" every term is the same and
    this is the trace).

    Parameters
    ----------
    system : GearPair, Train or System
        Converted by :func:`as_system`.
    contact_fraction : sequence of float
        Per mesh: the fraction of the time in contact (either flank), in [0, 1].

    Returns
    -------
    float
        In 1/s.
    """
    s = as_system(system)
    gap = trace_per_s(s, contact_code([FREE] * s.n_meshes))
    return gap + sum(float(f) * (trace_per_s(s, contact_code([DRIVE if k == j else FREE for k in range(s.n_meshes)]))
                                 - gap) for j, f in enumerate(contact_fraction))


def resonance_speeds(train, harmonics=(1,)) -> list[tuple[float, str]]:
    """Speeds of the speed body at which a mesh frequency (or its harmonic h) equals a natural frequency.

    With every mesh in contact (:func:`natural_frequencies_hz`); rigid-body zeros are left out.

    Parameters
    ----------
    train : Train
    harmonics : tuple of int
        The mesh-frequency harmonics h.

    Returns
    -------
    list of (float, str)
        (speed (rpm), label), sorted by speed; the label ``"stage2 at 96.3 Hz"``, or
        ``"stage2 × 2 at 96.3 Hz"`` for h > 1.
    """
    out = []
    for f_n in natural_frequencies_hz(train):
        if f_n <= 0:
            continue
        for m, f_mesh in zip(train.meshes, train.mesh_hz):
            for h in harmonics:
                out.append((train.speed_rpm * f_n / (h * f_mesh), f"{m.name}{'' if h == 1 else f' × {h}'} at "
                                                                  f"{f_n:.4g} Hz"))
    return sorted(out)

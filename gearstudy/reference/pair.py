"""Independent high-accuracy reference integrator for eq. (6) of the paper (and its
model extensions: free shafts, a rectangular mesh-stiffness wave, the SDOF gear pair).

This module deliberately imports nothing else from ``gearstudy``: it is used to verify
the package (tests, regression goldens, the report's cross-check), so it re-derives the
model from the paper with plain numpy/scipy.

Model (SI units), state x = [theta1, theta2, dtheta1, dtheta2]::

    delta = rb1*theta1 - rb2*theta2 - e(t),   e(t) = em + er*sin(w t + phi),
    w = 2*pi*speed_rpm*z1/60
    f(delta) = delta - b (delta > b), 0 (|delta| <= b), delta + b (delta < -b)
    I1 th1'' + ct1 th1' + rb1 cm delta' + kt1 th1 + rb1 k(t) f(delta) =  T1
    I2 th2'' + ct2 th2' - rb2 cm delta' + kt2 th2 - rb2 k(t) f(delta) = -T2

(``delta' = rb1 th1' - rb2 th2' - e'``).  ``mesh_damping="contact"`` switches the
``cm`` term off inside the dead zone.

Extensions (keys of EXTENSIONS, not in the paper; the defaults give eq. (6) bit for
bit): k(t) = km (1 + km_var (2 - eps)) for s in [0, eps - 1) (two tooth pairs) and
km (1 - km_var (eps - 1)) for s in [eps - 1, 1) (one pair), s = (w t mod 2 pi)/2 pi
(from w t, not w t + phi), eps = contact_ratio in (1, 2); km_var = 0 is the paper's
constant km.  Free shafts kt1 = kt2 = 0: the rigid-body angle never feeds back; the
state is integrated as z = [y, theta2, y', theta2'], y = rb1 theta1 - rb2 theta2, and
reported in the frame theta2 = 0; Floquet multipliers and Lyapunov exponents are those
of the reduced state [y, y', theta2'] ([y, y'] if ct1 = ct2 = 0).  With ct1 = ct2 = 0
delta obeys the SDOF gear pair m_e delta'' + c_m delta' + k_m f(delta) = F_m - m_e e'',
1/m_e = rb1^2/I1 + rb2^2/I2, F_m = m_e (rb1 T1/I1 + rb2 T2/I2), or dimensionless
x'' + 2 zeta x' + f(x) = F + (e_r/b) Omega^2 sin(Omega tau + phi) (sdof_parameters),
integrated independently by reference_sdof.

Method
------
Region by region: the state space is split by the surfaces delta = +b and
delta = -b into region +1 (drive-side contact, delta > b), 0 (dead zone) and -1
(back-side contact, delta < -b).  Inside a region (and a stiffness stage) the model is
a linear ODE ``x' = A x + c0 + cs sin(psi) + cc cos(psi)``, psi = w t + phi, whose
right-hand side is selected by the *region index* (never by a sign test on delta), so
nothing chatters at the switching surface.  Each piece is integrated with
``scipy.integrate.solve_ivp(method="DOP853", rtol=1e-12)`` and a terminal event on the
surface(s) bounding it; the run restarts at the event with the neighbour region's
right-hand side.  The stiffness-stage switches are known instants: the solver stops
there and restarts with the same (continuous) state; no saltation, also for the
variational equations.  Non-terminal events on d(delta)/dt = 0 give the exact DTE
extremes and catch grazing crossings that a step skipped: when an extremum lies
beyond the region's surface by more than rounding (1e-13 of the DTE scale), delta
is monotone between consecutive extrema, so the first crossing is the brentq root,
on the dense output of a re-integration of that piece, in the last node interval
(segment start, extrema before it) that starts on the region's side; the run
restarts there in the neighbour region.  An extremum beyond the surface within
rounding is a tangency, not a crossing.  After a switch delta moves away from the
surface just crossed and is monotone up to its next extremum, so an event on that
surface before an extremum is spurious: a step spanning a whole shallow dip and return
makes the event function go 0 -> wrong sign -> right sign, and the root finder may
return the root at the segment start.  Such a segment is redone with that surface
disarmed up to the extremum (a terminal event there), then with every surface armed.
Every restart advances time (a stall raises), so the integration terminates also at
grazing.

Public API: PAPER, EXTENSIONS, RTOL, ATOL, STATE_SCALE; static_equilibrium,
static_state, sdof_parameters, km_factors, is_free; reference_run, reference_flow,
reference_sdof; reference_floquet, reference_lle, reference_sdof_lle,
reference_lle_two_trajectories; reference_orbit (Newton shooting),
linear_orbit_state, grazing_backlash; reference_period, poincare_drift;
region_matrices, natural_frequencies_hz, classify_regime, dte_margin, mesh_period_s,
crosscheck.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

__all__ = [
    "PAPER",
    "EXTENSIONS",
    "RTOL",
    "ATOL",
    "STATE_SCALE",
    "static_equilibrium",
    "static_state",
    "sdof_parameters",
    "km_factors",
    "is_free",
    "reference_sdof",
    "reference_sdof_lle",
    "reference_lle_two_trajectories",
    "reference_orbit",
    "linear_orbit_state",
    "grazing_backlash",
    "crosscheck",
    "reference_run",
    "reference_floquet",
    "reference_lle",
    "reference_period",
    "reference_flow",
    "reference_torque_run",
    "natural_frequencies_hz",
    "poincare_drift",
    "region_matrices",
    "classify_regime",
    "dte_margin",
    "mesh_period_s",
]

# Paper parameters (keys by paper symbol, SI units).  speed_rpm is NOT given in the
# paper: 1500 rpm (625 Hz mesh) is the project's assumption.
PAPER = {
    "z1": 25,
    "z2": 98,
    "m": 6.5e-3,
    "I1": 0.207,
    "I2": 44.355,
    "rb1": 0.1,
    "rb2": 0.4,
    "kt1": 0.254e6,
    "kt2": 4.027e6,
    "ct1": 500.0,
    "ct2": 500.0,
    "cm": 800.0,
    "km": 6.0e6,
    "em": 2.0e-5,
    "er": 3.0e-5,
    "T1": 100.0,
    "T2": 300.0,
    "phi": 0.0,
    "backlash_m": 2.0e-5,
    "speed_rpm": 1500.0,
}

# Model extensions (issue 12), not in the paper; the defaults reproduce eq. (6) exactly.
EXTENSIONS = {
    "contact_ratio": 1.6,   # epsilon, 1 < epsilon < 2: share of the mesh period with two pairs + 1
    "km_var": 0.0,          # peak-to-peak mesh-stiffness variation over the mean km
}

RTOL = 1e-12
# Typical magnitudes of the state components (angles ~1e-5 rad, rates ~1e-2 rad/s);
# the absolute tolerance is RTOL times these.
STATE_SCALE = np.array([1e-5, 1e-5, 1e-2, 1e-2])
ATOL = RTOL * STATE_SCALE
# Free shafts, internal state z = [y, theta2, y', theta2'] (y = rb1 theta1 - rb2 theta2, m)
Z_SCALE = np.array([1e-6, 1e-5, 1e-3, 1e-2])

_REGIME_NAMES = ("no-impact", "single-sided", "double-sided", "no-contact")


# ----------------------------------------------------------------------------- model
def _params(p):
    q = dict(PAPER)
    q.update(EXTENSIONS)
    if p is not None:
        unknown = set(p) - set(PAPER) - set(EXTENSIONS) - {"mesh_damping"}
        if unknown:
            raise KeyError(f"unknown parameter(s) {sorted(unknown)}")
        q.update(p)
    eps, kv = float(q["contact_ratio"]), float(q["km_var"])
    if not 1.0 < eps < 2.0:
        raise ValueError(f"contact_ratio must satisfy 1 < contact_ratio < 2, got {eps!r}")
    if kv != 0.0 and not (0.0 <= kv and kv * (eps - 1.0) < 1.0):
        raise ValueError(f"km_var must satisfy 0 <= km_var < 1/(contact_ratio - 1), got {kv!r}")
    for key in ("kt1", "kt2", "ct1", "ct2", "cm"):
        if q[key] < 0:
            raise ValueError(f"{key} must be >= 0, got {q[key]!r}")
    return q


def mesh_period_s(p):
    """Mesh period T = 60/(speed_rpm·z1) (s) of eq. (6).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.

    Returns
    -------
    float
        T (s).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    q = _params(p)
    return 60.0 / (q["speed_rpm"] * q["z1"])


def _omega(q):
    return 2.0 * math.pi * q["speed_rpm"] * q["z1"] / 60.0


def is_free(p):
    """True for free shafts (kt1 = kt2 = 0): the pair has a rigid-body rotation.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.

    Returns
    -------
    bool
    """
    q = _params(p)
    return q["kt1"] == 0 and q["kt2"] == 0


def km_factors(p):
    """Stiffness factors (two-pair interval s in [0, eps-1), one-pair interval [eps-1, 1)).

    k_mesh = km * factor; the time average is km, the peak-to-peak variation km*km_var.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.

    Returns
    -------
    two_pairs : float
        1 + km_var (2 − eps).
    one_pair : float
        1 − km_var (eps − 1).
    """
    q = _params(p)
    eps, kv = float(q["contact_ratio"]), float(q["km_var"])
    return 1.0 + kv * (2.0 - eps), 1.0 - kv * (eps - 1.0)


def region_matrices(p, region, mesh_damping="always", km_factor=1.0):
    """Return (A, c0, cs, cc) with x' = A x + c0 + cs sin(psi) + cc cos(psi) in `region`.

    region: +1 (delta > b), 0 (|delta| <= b), -1 (delta < -b); physical coordinates
    x = [theta1, theta2, theta1', theta2'].  km_factor scales the mesh stiffness (the
    rectangular-wave stage, see km_factors); 1.0 is the paper's constant km.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    region : {1, 0, -1}
        Drive-side contact, dead zone, back-side contact.
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).

    km_factor : float
        Mesh-stiffness factor of the stage.

    Returns
    -------
    A : numpy.ndarray
        (4, 4) system matrix.
    c0, cs, cc : numpy.ndarray
        (4,) constant, sine and cosine forcing (rad/s²), psi = w t + phi.

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    q = _params(p)
    if mesh_damping not in ("always", "contact"):
        raise ValueError("mesh_damping must be 'always' or 'contact'")
    I1, I2, rb1, rb2 = q["I1"], q["I2"], q["rb1"], q["rb2"]
    kt1, kt2, ct1, ct2 = q["kt1"], q["kt2"], q["ct1"], q["ct2"]
    b, em, er = q["backlash_m"], q["em"], q["er"]
    w = _omega(q)
    km = q["km"] if km_factor == 1.0 else q["km"] * km_factor
    ke = km if region != 0 else 0.0
    ce = q["cm"] if (mesh_damping == "always" or region != 0) else 0.0
    # mesh force Fm = cm*delta' + km*f(delta) = qv.x + f0 + fs sin(psi) + fc cos(psi)
    qv = np.array([ke * rb1, -ke * rb2, ce * rb1, -ce * rb2])
    f0 = -ke * (em + region * b)
    fs = -ke * er
    fc = -ce * er * w
    A = np.zeros((4, 4))
    A[0, 2] = 1.0
    A[1, 3] = 1.0
    A[2] = (np.array([-kt1, 0.0, -ct1, 0.0]) - rb1 * qv) / I1
    A[3] = (np.array([0.0, -kt2, 0.0, -ct2]) + rb2 * qv) / I2
    c0 = np.array([0.0, 0.0, (q["T1"] - rb1 * f0) / I1, (-q["T2"] + rb2 * f0) / I2])
    cs = np.array([0.0, 0.0, -rb1 * fs / I1, rb2 * fs / I2])
    cc = np.array([0.0, 0.0, -rb1 * fc / I1, rb2 * fc / I2])
    return A, c0, cs, cc


class _Base:
    """Region/stage bookkeeping shared by the 2-DOF system and the SDOF gear pair.

    Subclasses set: n, w, T, phi, b, dscale, scale (typical state magnitudes, for
    atol), factors (stiffness factors per stage), eps (contact ratio), mats[(region,
    stage)] and implement delta, ddelta, delta_arr.
    """

    def _build(self):
        self.rhs = {key: self._make_rhs(*m) for key, m in self.mats.items()}
        self.rhs_var = {key: self._make_rhs_var(*m) for key, m in self.mats.items()}

    def _make_rhs(self, A, c0, cs, cc):
        w, phi = self.w, self.phi

        def rhs(t, x):
            psi = w * t + phi
            return A @ x + c0 + cs * math.sin(psi) + cc * math.cos(psi)

        return rhs

    def _make_rhs_var(self, A, c0, cs, cc):
        w, phi, n = self.w, self.phi, self.n

        def rhs(t, y):
            psi = w * t + phi
            out = np.empty(n + n * n)
            out[:n] = A @ y[:n] + c0 + cs * math.sin(psi) + cc * math.cos(psi)
            out[n:] = (A @ y[n:].reshape(n, n)).ravel()
            return out

        return rhs

    # -- mesh-stiffness stages (time switching, known in advance)
    def stage_interval(self, t, t_end):
        """(stage, t_stop): the stiffness stage on [t, t_stop), t_stop <= t_end.

        Stage 0: two tooth pairs (s in [0, eps-1)), stage 1: one pair; s = frac(t/T),
        measured from w t (not w t + phi).  With km_var = 0 there is one stage and no
        stop.  A switch within 1e-12 T of t_end is taken as t_end.
        """
        if len(self.factors) == 1:
            return 0, t_end
        T, e1 = self.T, self.eps - 1.0
        k = math.floor(t / T)
        t_stop = t_end
        for c in (k + e1, k + 1.0, k + 1.0 + e1, k + 2.0):
            ts = c * T
            if ts > t + 1e-12 * T:
                t_stop = min(ts, t_end)
                break
        if t_end - t_stop <= 1e-12 * T:
            # a switch within rounding of t_end (e.g. t_end = n*h from a sample grid, the
            # switch at (k+1)*T): stopping there would leave an unintegrated sliver that the
            # main loop skips, and drop the sample at t_end
            t_stop = t_end
        mid = 0.5 * (t + t_stop)
        s = mid / T - math.floor(mid / T)
        return (0 if s < e1 else 1), t_stop

    def stage_at(self, t):
        return self.stage_interval(t, math.inf)[0]

    def region_of(self, t, x):
        d = self.delta(t, x)
        if d > self.b:
            return 1
        if d < -self.b:
            return -1
        return 0

    # -- events for a region: list of (func, new_region)
    def events_for(self, region):
        b = self.b
        evs = []
        if region == 1:
            def e_down(t, y):
                return self.delta(t, y) - b
            e_down.terminal, e_down.direction = True, -1
            evs.append((e_down, 0 if b > 0 else -1))
        elif region == -1:
            def e_up(t, y):
                return self.delta(t, y) + b
            e_up.terminal, e_up.direction = True, 1
            evs.append((e_up, 0 if b > 0 else 1))
        else:
            def e_drive(t, y):
                return self.delta(t, y) - b
            e_drive.terminal, e_drive.direction = True, 1

            def e_back(t, y):
                return self.delta(t, y) + b
            e_back.terminal, e_back.direction = True, -1
            evs.append((e_drive, 1))
            evs.append((e_back, -1))

        def e_ext(t, y):
            return self.ddelta(t, y)
        e_ext.terminal, e_ext.direction = False, 0
        return evs, e_ext

    def place_in_region(self, t, x, region):
        """Nudge x[0] by ulps so that delta lies strictly on the side of `region`.

        (x[0] is theta1, or the relative coordinate y of the reduced systems: delta
        increases with it.)  The event root is found to ~4 ulp; this guarantees that a
        re-crossing of the same surface right after a restart produces a sign change of
        the event function (the perturbation is ~1e-20 m).
        """
        x = np.array(x, dtype=float)
        b = self.b

        def ok(d):
            if region == 1:
                return d > b
            if region == -1:
                return d < -b
            return -b <= d <= b if b > 0 else True

        toward = {1: np.inf, -1: -np.inf}
        for _ in range(200):
            d = self.delta(t, x[: self.n])
            if ok(d):
                return x
            if region == 0:
                direction = -np.inf if d > b else np.inf
            else:
                direction = toward[region]
            x[0] = np.nextafter(x[0], direction)
        return x

    def wrong_side(self, region, d):
        """Signed distance of delta values d beyond the surfaces bounding `region`
        (> 0: on the wrong side), and the surface (+b or -b) concerned."""
        b = self.b
        d = np.asarray(d, dtype=float)
        if region == 1:
            return b - d, np.full(d.shape, 1.0)
        if region == -1:
            return d + b, np.full(d.shape, -1.0)
        if b == 0:
            return np.full(d.shape, -np.inf), np.ones(d.shape)
        up = d - b
        dn = -b - d
        return np.maximum(up, dn), np.where(up >= dn, 1.0, -1.0)


class _System(_Base):
    """Eq. (6): pre-computed per-region (and per-stiffness-stage) right-hand sides.

    Grounded shafts: internal state = physical x = [theta1, theta2, theta1', theta2'].
    Free shafts (kt1 = kt2 = 0): internal state z = [y, theta2, y', theta2'] with
    y = rb1 theta1 - rb2 theta2 (so delta = y - e(t)); y, y' and theta2' never depend
    on the rigid angle theta2 (nor, if ct1 = ct2 = 0, on theta2'), and integrating y
    directly avoids the cancellation rb1 theta1 - rb2 theta2 of two growing angles.
    """

    n = 4

    def __init__(self, p, mesh_damping="always"):
        self.q = q = _params(p)
        if "mesh_damping" in q and q["mesh_damping"] != mesh_damping:
            raise ValueError(f"p['mesh_damping']={q['mesh_damping']!r} conflicts with "
                             f"mesh_damping={mesh_damping!r}: pass it as the argument")
        self.mesh_damping = mesh_damping
        self.w = _omega(q)
        self.T = 2.0 * math.pi / self.w
        self.phi = q["phi"]
        self.b = float(q["backlash_m"])
        if self.b < 0:
            raise ValueError("backlash_m must be >= 0")
        self.rb1, self.rb2 = q["rb1"], q["rb2"]
        self.em, self.er = q["em"], q["er"]
        self.dscale = abs(self.b) + self.er + abs(self.em) + 1e-9
        self.eps = float(q["contact_ratio"])
        self.factors = (1.0,) if q["km_var"] == 0 else km_factors(q)
        self.free = q["kt1"] == 0 and q["kt2"] == 0
        if self.free:
            rb1, rb2 = self.rb1, self.rb2
            # x = S z, z = Sinv x
            self.S = np.array([[1 / rb1, rb2 / rb1, 0, 0], [0, 1, 0, 0],
                               [0, 0, 1 / rb1, rb2 / rb1], [0, 0, 0, 1.0]])
            self.Sinv = np.array([[rb1, -rb2, 0, 0], [0, 1, 0, 0],
                                  [0, 0, rb1, -rb2], [0, 0, 0, 1.0]])
            self.scale = Z_SCALE
            self.da, self.db = 1.0, 0.0
            # reduced state (the components the rest never depends on are dropped)
            self.reduced = (0, 2, 3) if (q["ct1"] > 0 or q["ct2"] > 0) else (0, 2)
        else:
            self.scale = STATE_SCALE
            self.da, self.db = self.rb1, self.rb2
            self.reduced = (0, 1, 2, 3)
        self.mats = {}
        for r in (-1, 0, 1):
            for st, fac in enumerate(self.factors):
                A, c0, cs, cc = region_matrices(q, r, mesh_damping, fac)
                if self.free:
                    A, c0, cs, cc = self.Sinv @ A @ self.S, self.Sinv @ c0, self.Sinv @ cs, self.Sinv @ cc
                self.mats[(r, st)] = (A, c0, cs, cc)
        self._build()

    # -- coordinates
    def to_internal(self, x):
        x = np.asarray(x, dtype=float)[:4]
        return self.Sinv @ x if self.free else x.copy()

    def to_physical(self, z):
        """Physical state; free shafts: in the frame theta2 = 0 (angles are defined only
        up to the rigid rotation), velocities unchanged."""
        z = np.asarray(z, dtype=float)
        if not self.free:
            return z.copy()
        zz = z.copy()
        zz[..., 1] = 0.0
        return zz @ self.S.T

    def atol_internal(self, atol):
        atol = np.asarray(atol, dtype=float)
        return atol * (self.scale / STATE_SCALE) if self.free else atol

    # -- scalar observables
    def delta(self, t, x):
        return self.da * x[0] - self.db * x[1] - self.em - self.er * math.sin(self.w * t + self.phi)

    def ddelta(self, t, x):
        return self.da * x[2] - self.db * x[3] - self.er * self.w * math.cos(self.w * t + self.phi)

    def delta_arr(self, t, X):
        return self.da * X[:, 0] - self.db * X[:, 1] - self.em - self.er * np.sin(self.w * t + self.phi)

    def ddelta_arr(self, t, X):
        return self.da * X[:, 2] - self.db * X[:, 3] - self.er * self.w * np.cos(self.w * t + self.phi)


class _SdofSystem(_Base):
    """m delta'' + c delta' + k(t) f(delta) = F + m er w^2 sin(w t + phi); state [delta, delta'].

    The free-shaft gear pair with ct1 = ct2 = 0 (m = m_e, c = c_m, k = k_m, F = F_m),
    or its dimensionless form (m = k = b = 1, c = 2 zeta, w = Omega, er = e_r/b).
    """

    n = 2

    def __init__(self, m, c, k, b, F, er, w, phi=0.0, contact_ratio=1.6, km_var=0.0,
                 mesh_damping="always"):
        if not (m > 0 and k > 0 and w > 0 and c >= 0 and b >= 0):
            raise ValueError("SDOF needs m > 0, k > 0, w > 0, c >= 0, b >= 0")
        if mesh_damping not in ("always", "contact"):
            raise ValueError("mesh_damping must be 'always' or 'contact'")
        self.mesh_damping = mesh_damping
        self.w, self.T, self.phi, self.b = float(w), 2 * math.pi / w, float(phi), float(b)
        self.eps = float(contact_ratio)
        q = _params({"contact_ratio": contact_ratio, "km_var": km_var})
        self.factors = (1.0,) if km_var == 0 else km_factors(q)
        self.em, self.er = 0.0, 0.0          # delta is the state itself
        self.m, self.c, self.k, self.F = float(m), float(c), float(k), float(F)
        self.er_f = float(er)                # e(t) amplitude (forcing only)
        self.dscale = b + abs(F) / k + abs(er) * w * w * m / k + abs(er) + 1e-300
        self.scale = np.array([self.dscale, self.dscale * w])
        self.reduced = (0, 1)
        self.mats = {}
        fs = m * er * w * w
        for r in (-1, 0, 1):
            for st, fac in enumerate(self.factors):
                ke = (k if fac == 1.0 else k * fac) if r != 0 else 0.0
                ce = c if (mesh_damping == "always" or r != 0) else 0.0
                A = np.array([[0.0, 1.0], [-ke / m, -ce / m]])
                c0 = np.array([0.0, (F + ke * r * b) / m])
                cs = np.array([0.0, fs / m])
                self.mats[(r, st)] = (A, c0, cs, np.zeros(2))
        self._build()

    def to_internal(self, x):
        return np.asarray(x, dtype=float)[:2].copy()

    def to_physical(self, z):
        return np.asarray(z, dtype=float).copy()

    def atol_internal(self, atol):
        return np.asarray(atol, dtype=float)

    def delta(self, t, x):
        return x[0]

    def ddelta(self, t, x):
        return x[1]

    def delta_arr(self, t, X):
        return X[:, 0].copy()

    def ddelta_arr(self, t, X):
        return X[:, 1].copy()


# ------------------------------------------------------------------- static equilibrium
def _dead_zone(d, b):
    if d > b:
        return d - b
    if d < -b:
        return d + b
    return 0.0


def _delta_for_force(F, km, b):
    """delta with km f(delta) = F (delta = 0 inside the dead zone when F = 0)."""
    if F > 0:
        return b + F / km
    if F < 0:
        return -b + F / km
    return 0.0


def static_state(p):
    """Initial state [theta1, theta2, theta1', theta2'] of the mean load at e = em.

    Grounded shafts (kt1 > 0 or kt2 > 0): the static equilibrium, rates zero.  Free
    shafts (kt1 = kt2 = 0): theta2 = 0 (angles are defined only up to the rigid
    rotation), delta = delta_static with km f(delta_static) = F_mesh, where
    F_mesh = F_m = m_e (rb1 T1/I1 + rb2 T2/I2) if ct1 = ct2 = 0 (rates zero; with
    unbalanced torques the pair then accelerates as a whole), else the steady free
    rotation theta1' = (rb2/rb1) v, theta2' = v, v = (rb2 T1 - rb1 T2) /
    (ct1 rb2^2/rb1 + ct2 rb1) with F_mesh = (T1 - ct1 theta1')/rb1 (= F_m when the
    torques balance): an exact steady state of the mean load.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.

    Returns
    -------
    numpy.ndarray
        (4,) [theta1, theta2 (rad), theta1', theta2' (rad/s)].

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    q = _params(p)
    rb1, rb2, kt1, kt2, km = q["rb1"], q["rb2"], q["kt1"], q["kt2"], q["km"]
    b, em, T1, T2 = q["backlash_m"], q["em"], q["T1"], q["T2"]
    if kt1 > 0 and kt2 > 0:
        th1, th2 = static_equilibrium(q)
        return np.array([th1, th2, 0.0, 0.0])
    if kt1 == 0 and kt2 == 0:
        ct1, ct2 = q["ct1"], q["ct2"]
        if ct1 == 0 and ct2 == 0:
            F, v = sdof_parameters(q)["F_m"], 0.0
        else:
            v = (rb2 * T1 - rb1 * T2) / (ct1 * rb2 ** 2 / rb1 + ct2 * rb1)
            F = (T1 - ct1 * (rb2 / rb1) * v) / rb1
        d = _delta_for_force(F, km, b)
        return np.array([(d + em) / rb1, 0.0, (rb2 / rb1) * v, v])
    th1, th2 = static_equilibrium(q)
    return np.array([th1, th2, 0.0, 0.0])


def static_equilibrium(p):
    """Static equilibrium (zero rates) at e = em.  Returns (theta1, theta2).

    Both shafts grounded: eliminating the angles from the two static equations gives
    the scalar equation ``delta + km*f(delta)*(rb1^2/kt1 + rb2^2/kt2) - (rb1 T1/kt1 +
    rb2 T2/kt2 - em) = 0``, monotone in delta, solved with brentq.  One free shaft
    (kt1 = 0: F = T1/rb1; kt2 = 0: F = T2/rb2): delta from km f(delta) = F.  Both free:
    see static_state (theta2 = 0).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.

    Returns
    -------
    theta1, theta2 : float
        The angles (rad).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    q = _params(p)
    rb1, rb2, kt1, kt2, km = q["rb1"], q["rb2"], q["kt1"], q["kt2"], q["km"]
    b, em = q["backlash_m"], q["em"]
    if kt1 == 0 or kt2 == 0:
        if kt1 == 0 and kt2 == 0:
            x = static_state(q)
            return float(x[0]), float(x[1])
        if kt1 == 0:
            F = q["T1"] / rb1
            theta2 = (-q["T2"] + rb2 * F) / kt2
            d = _delta_for_force(F, km, b)
            return (d + em + rb2 * theta2) / rb1, theta2
        F = q["T2"] / rb2
        theta1 = (q["T1"] - rb1 * F) / kt1
        d = _delta_for_force(F, km, b)
        return theta1, (rb1 * theta1 - em - d) / rb2
    d_free = rb1 * q["T1"] / kt1 + rb2 * q["T2"] / kt2 - em
    comp = rb1 ** 2 / kt1 + rb2 ** 2 / kt2

    def g(d):
        return d + km * _dead_zone(d, b) * comp - d_free

    span = abs(d_free) + b + 1e-9
    lo, hi = -span * 2 - 1e-6, span * 2 + 1e-6
    delta = brentq(g, lo, hi, xtol=1e-22, rtol=4 * np.finfo(float).eps, maxiter=500)
    F = km * _dead_zone(delta, b)
    theta1 = (q["T1"] - rb1 * F) / kt1
    theta2 = (-q["T2"] + rb2 * F) / kt2
    return theta1, theta2


def sdof_parameters(p):
    """The free-shaft pair as the SDOF gear pair, physical and dimensionless.

    m_e delta'' + c_m delta' + k_m f(delta) = F_m - m_e e''(t) (exact for kt1 = kt2 = 0
    and ct1 = ct2 = 0), 1/m_e = rb1^2/I1 + rb2^2/I2, F_m = m_e (rb1 T1/I1 + rb2 T2/I2);
    dimensionless (x = delta/b, tau = w_n t): x'' + 2 zeta x' + f(x) = F + (e_r/b)
    Omega^2 sin(Omega tau + phi), w_n = sqrt(k_m/m_e), zeta = c_m/(2 sqrt(k_m m_e)),
    F = F_m/(k_m b), Omega = w/w_n.  Returns a dict with m_e, c_m, k_m, F_m, omega,
    omega_n, zeta, F, er_over_b, Omega, b (F and er_over_b are inf when b = 0).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.

    Returns
    -------
    dict
        ``m_e`` (kg), ``c_m`` (N·s/m), ``k_m`` (N/m), ``F_m`` (N), ``omega``, ``omega_n`` (rad/s),
        ``zeta``, ``F``, ``er_over_b``, ``Omega`` (dimensionless), ``b`` (m), ``phi`` (rad).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    q = _params(p)
    me = 1.0 / (q["rb1"] ** 2 / q["I1"] + q["rb2"] ** 2 / q["I2"])
    Fm = me * (q["rb1"] * q["T1"] / q["I1"] + q["rb2"] * q["T2"] / q["I2"])
    wn = math.sqrt(q["km"] / me)
    w = _omega(q)
    b = q["backlash_m"]
    return {"m_e": me, "c_m": q["cm"], "k_m": q["km"], "F_m": Fm, "omega": w, "omega_n": wn,
            "zeta": q["cm"] / (2 * math.sqrt(q["km"] * me)),
            "F": Fm / (q["km"] * b) if b > 0 else math.inf,
            "er_over_b": q["er"] / b if b > 0 else math.inf,
            "Omega": w / wn, "b": b, "phi": q["phi"]}


# -------------------------------------------------------------------- integrator core
class _Integrator:
    """Region-by-region DOP853 integration with events (any _Base system)."""

    def __init__(self, sys, rtol=RTOL, atol=None, max_step=None):
        self.sys = sys
        self.rtol = rtol
        self.atol = np.asarray(sys.scale * RTOL if atol is None else atol, dtype=float)
        self.max_step = max_step if max_step is not None else sys.T / 4.0
        self.h = None  # last step size, reused as first_step of the next segment
        self.n_segments = 0
        self.n_redo = 0      # grazing crossings located from a wrong-side extremum
        self.n_spurious = 0  # rejected event roots on the surface just crossed
        self.nfev = 0

    def _tol(self):
        return 1e-13 * self.sys.dscale

    def _first_wrong(self, region, ext_t, ext_y):
        """Index of the first d(delta)/dt = 0 point clearly beyond the region's surface
        (farther than rounding, 1e-13 of the DTE scale), else None.  An extremum on the
        wrong side within rounding is a tangency, not a crossing."""
        if len(ext_t) == 0:
            return None
        s = self.sys
        d = s.delta_arr(np.asarray(ext_t), np.asarray(ext_y)[:, : s.n])
        beyond, _ = s.wrong_side(region, d)
        idx = np.nonzero(beyond > self._tol())[0]
        return int(idx[0]) if len(idx) else None

    def _solve(self, rhs, t0, t1, x, atol, first, **kw):
        if first is not None:
            first = min(first, t1 - t0)
            if not first > 0:
                first = None
        sol = solve_ivp(rhs, (t0, t1), x, method="DOP853", rtol=self.rtol, atol=atol,
                        first_step=first, max_step=self.max_step, **kw)
        self.nfev += sol.nfev
        if sol.status < 0:
            raise RuntimeError(f"reference integration failed at t={t0}: {sol.message}")
        return sol

    def _locate_grazing(self, rhs, t, x, atol, first, region, ext_t, ext_y, bad):
        """Crossing time and state of the surface missed before extremum `bad`.

        Between consecutive d(delta)/dt = 0 points delta is monotone, so with the
        segment start and the extrema before t_x = ext_t[bad] as nodes, the crossing
        is the root (brentq on the dense output) in the last node interval that starts
        on the region's side; tangencies (wrong side within rounding) before it are not
        crossings.  The piece is re-integrated (same tolerances) with dense output.
        """
        s = self.sys
        t_x = float(ext_t[bad])
        nodes_t = [t] + [float(v) for v in ext_t[:bad]] + [t_x]
        nodes_y = [x[: s.n]] + [np.asarray(v)[: s.n] for v in ext_y[:bad]] + [np.asarray(ext_y[bad])[: s.n]]
        d_x = s.delta(t_x, nodes_y[-1])
        _, surf = s.wrong_side(region, np.array([d_x]))
        surf = float(surf[0])
        new_region = (0 if s.b > 0 else -int(surf)) if region != 0 else int(surf)

        def right(tt, yy):  # > 0 on the region's side of the surface concerned
            d = s.delta(tt, yy)
            return (d - s.b) if surf > 0 and region == 1 else \
                   (-s.b - d) if region == -1 else \
                   (s.b - d) if surf > 0 else (d + s.b)

        g = [right(tt, yy) for tt, yy in zip(nodes_t, nodes_y)]
        j = max((i for i in range(len(g) - 1) if g[i] > 0), default=None)
        if j is None:
            return t, np.array(x, dtype=float), new_region
        ta, tb = nodes_t[j], nodes_t[j + 1]
        if not tb > ta:
            return ta, np.array(ext_y[j - 1] if j else x, dtype=float), new_region
        # state at ta by continuing from the segment start (no dense output needed)
        if ta > t:
            xa = np.array(self._solve(rhs, t, ta, x, atol, first).y[:, -1], dtype=float)
        else:
            xa = np.array(x, dtype=float)
        dense = self._solve(rhs, ta, tb, xa, atol, first, dense_output=True)
        gd = lambda tt: right(tt, dense.sol(tt)[: s.n])  # noqa: E731
        if gd(tb) >= 0:  # the interpolant disagrees with the event state in rounding only
            tc = tb
        elif gd(ta) <= 0:
            tc = ta
        else:
            tc = brentq(gd, ta, tb, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=200)
        return float(tc), np.array(dense.sol(tc), dtype=float), new_region

    def advance(self, x, t, t_end, region, t_eval=None, var=False, on_switch=None,
                on_extremum=None):
        """Integrate from (t, x) in `region` to t_end (internal coordinates).

        Returns (x_end, region_end, samples) with samples an (m x len(x)) array at the
        t_eval times.  on_switch(t, x_before, old_region, new_region) is called at each
        region change, on_extremum(t, x, region) at each d(delta)/dt = 0.  When
        var=True, x has n + n^2 entries (state + row-major fundamental matrix), and
        on_switch may return a replacement state (saltation).  Stiffness-stage switches
        (km_var > 0) are integration stops with a continuous state.
        """
        s = self.sys
        n = s.n
        rhs_table = s.rhs_var if var else s.rhs
        atol = self.atol if not var else self._atol_var()
        x = np.array(x, dtype=float)
        samples = []
        te = None if t_eval is None else np.asarray(t_eval, dtype=float)
        ie = 0
        stalls = 0
        # Departure from a switching surface.  Right after a switch delta moves away from
        # the surface just crossed and is monotone until its next extremum, so that
        # surface cannot be re-crossed before one.  `dep` is the region behind it (None
        # once an extremum has passed, or if delta' did not point away).  A step that
        # straddles a whole dip and return (near grazing) shows the event function
        # 0 -> (dip) -> wrong sign; the event's root finder may then return the root at
        # the segment start, i.e. the surface just crossed: a spurious switch back, and
        # the run would crawl on by ulps per switch.  Such an event (on the surface
        # behind, before any extremum) is rejected and the segment redone with that
        # surface disarmed and the extremum event terminal; the next segment starts at
        # the extremum with all surfaces armed.  Nothing changes unless this happens.
        dep = None
        disarm = False
        t_floor = None   # segment starts at a terminal extremum: drop its rounding twin
        while t_end - t > 1e-15 * max(1.0, abs(t_end)):
            stage, t_stop = s.stage_interval(t, t_end)
            rhs = rhs_table[(region, stage)]
            evs, e_ext = s.events_for(region)
            if disarm:
                evs = [ev for ev in evs if ev[1] != dep]
                e_ext.terminal = True
            events = [e for e, _ in evs] + [e_ext]
            first = self.h
            if first is not None:
                first = min(first, self.max_step, t_stop - t)
                if first <= 0:
                    first = None
            kw = {}
            n_pts = 0
            if te is not None and ie < len(te):
                jn = int(np.searchsorted(te, t_stop, side="right"))
                pts = te[ie:jn]
                n_pts = len(pts)
                if n_pts:
                    if pts[-1] < t_stop:
                        pts = np.append(pts, t_stop)
                    kw["t_eval"] = pts
                else:
                    kw["dense_output"] = False
            sol = self._solve(rhs, t, t_stop, x, atol, first, events=events, **kw)
            ext_t = sol.t_events[-1]
            ext_y = sol.y_events[-1]
            if t_floor is not None and len(ext_t):
                keep = np.asarray(ext_t) - t_floor > 1e-10 * s.T
                ext_t, ext_y = np.asarray(ext_t)[keep], np.asarray(ext_y)[keep]
            t_floor = None
            bad = self._first_wrong(region, ext_t, ext_y)
            self.n_segments += 1
            if (bad is None and sol.status == 1 and dep is not None and not disarm
                    and len(ext_t) == 0):
                fired = [i for i in range(len(evs)) if len(sol.t_events[i])]
                i = min(fired, key=lambda k: sol.t_events[k][0])
                if evs[i][1] == dep:
                    # spurious root on the surface behind (see above): redo the segment
                    self.n_spurious += 1
                    disarm = True
                    continue
            if "t_eval" not in kw and len(sol.t) >= 2:
                self.h = float(sol.t[-1] - sol.t[-2])
            if bad is not None:
                # a grazing crossing inside a step (an extremum beyond the surface)
                self.n_redo += 1
                t_new, x_new, new_region = self._locate_grazing(
                    rhs, t, x, atol, first, region, ext_t, ext_y, bad)
                if "t_eval" in kw:
                    m = int(np.searchsorted(sol.t[:n_pts], t_new, side="right"))
                    if m:
                        samples.append(np.asarray(sol.y[:, :m]).T.copy())
                    ie += m
                if on_extremum is not None:
                    for tt, yy in zip(ext_t, ext_y):
                        if tt < t_new:
                            on_extremum(tt, yy, region)
                status = 1
            else:
                if "t_eval" in kw:
                    m = min(len(sol.t), n_pts)
                    if m:
                        samples.append(np.asarray(sol.y[:, :m]).T.copy())
                    ie += m
                if on_extremum is not None:
                    for tt, yy in zip(ext_t, ext_y):
                        on_extremum(tt, yy, region)
                status = sol.status
                fired = [i for i in range(len(evs)) if len(sol.t_events[i])]
                if status == 1 and disarm and not fired:
                    # the (terminal) extremum of a disarmed departure: delta turns
                    # here; go on from it, same region, every surface armed
                    t = float(ext_t[-1])
                    x = np.array(ext_y[-1], dtype=float)
                    dep, disarm, t_floor = None, False, t
                    continue
                if status == 1:
                    i = min(fired, key=lambda k: sol.t_events[k][0])
                    t_new = float(sol.t_events[i][0])
                    x_new = np.array(sol.y_events[i][0], dtype=float)
                    new_region = evs[i][1]
            if len(ext_t):
                dep, disarm = None, False
            if status == 1:
                if t_new <= t:
                    stalls += 1
                    if stalls > 8:
                        raise RuntimeError(f"reference integration stalls at t={t} (region "
                                           f"{region}): repeated switches without progress")
                else:
                    stalls = 0
                if on_switch is not None:
                    repl = on_switch(t_new, x_new, region, new_region)
                    if repl is not None:
                        x_new = repl
                x_new[:n] = s.place_in_region(t_new, x_new[:n], new_region)
                away = s.ddelta(t_new, x_new[:n]) * (new_region - region) > 0
                dep, disarm = (region if away else None), False
                x, t, region = x_new, t_new, new_region
            else:
                x = np.array(sol.y[:, -1], dtype=float)
                if "t_eval" in kw and abs(sol.t[-1] - t_stop) > 1e-15 * max(1.0, abs(t_stop)):
                    raise RuntimeError("internal: t_stop must be the last t_eval point")
                t = t_stop
        out = np.vstack(samples) if samples else np.empty((0, len(x)))
        return x, region, out

    def _atol_var(self):
        s = self.sys.scale
        phi_atol = (RTOL * s[:, None] / s[None, :]).ravel()
        return np.concatenate([self.atol, phi_atol])


# ----------------------------------------------------------------------- classification
def classify_regime(dte_min, dte_max, b):
    """Regime from the DTE extremes (contract definitions).

    Parameters
    ----------
    dte_min, dte_max : float
        Extremes of delta over the window (m).
    b : float
        Backlash (m).

    Returns
    -------
    str
        ``no-impact`` (dte_min > b), ``double-sided`` (dte_min < −b), ``single-sided``
        (dte_max > b) or ``no-contact``.
    """
    if dte_min > b:
        return "no-impact"
    if dte_min < -b:
        return "double-sided"
    if dte_max > b:
        return "single-sided"
    return "no-contact"


def dte_margin(dte_min, dte_max, b):
    """Relative distance of the DTE extremes from the regime thresholds.

    margin = min(|dte_min - b|, |dte_min + b|, |dte_max - b|) / (dte_max - dte_min)

    These three distances decide the regime and the impact counts: dte_min vs +b
    (no-impact <-> contact loss), dte_min vs -b (back-side impacts), dte_max vs +b
    (drive-side contact at all).  (|dte_max + b| >= |dte_min + b| never matters.)

    Parameters
    ----------
    dte_min, dte_max : float
        Extremes of delta over the window (m).
    b : float
        Backlash (m).

    Returns
    -------
    float
        The margin (dimensionless); inf for a zero range.
    """
    rng = dte_max - dte_min
    d = min(abs(dte_min - b), abs(dte_min + b), abs(dte_max - b))
    if rng <= 0:
        return math.inf
    return d / rng


# ------------------------------------------------------------------------ reference run
def _run(sys, z0, t_transient_s, n_window_periods, samples_per_period, rtol, atol, max_step):
    """Core of reference_run / reference_sdof on internal coordinates from z0 at t = 0."""
    T = sys.T
    n_tr = int(round(t_transient_s / T))
    t_tr = n_tr * T
    n_win = int(n_window_periods)
    if n_win < 1:
        raise ValueError("n_window_periods must be >= 1")
    spp = int(samples_per_period)
    if spp < 1:
        raise ValueError("samples_per_period must be >= 1")
    x = np.array(z0, dtype=float)
    region = sys.region_of(0.0, x)
    x = sys.place_in_region(0.0, x, region)
    integ = _Integrator(sys, rtol=rtol, atol=sys.scale * rtol if atol is None else atol,
                        max_step=max_step)

    if t_tr > 0:
        x, region, _ = integ.advance(x, 0.0, t_tr, region)

    t_end = (n_tr + n_win) * T
    k = np.arange(n_win * spp + 1)
    t_samp = (n_tr * spp + k) * (T / spp)
    t_samp[-1] = t_end
    t_samp[0] = t_tr
    visits = {region}
    entries = {"drive": [], "back": []}
    extrema = []

    def on_switch(t, xx, old, new):
        visits.add(new)
        if new == 1:
            entries["drive"].append(t)
        elif new == -1:
            entries["back"].append(t)

    ext_t = []

    def on_ext(t, yy, reg):
        extrema.append(sys.delta(t, yy[: sys.n]))
        ext_t.append(t)

    # the first sample (t_tr) is the current state; integrate over the remaining ones
    x0w = x.copy()
    x_end, region_end, samp = integ.advance(x, t_tr, t_end, region, t_eval=t_samp[1:],
                                            on_switch=on_switch, on_extremum=on_ext)
    X = np.vstack([x0w[None, :], samp])
    if X.shape[0] != len(t_samp):
        raise RuntimeError(f"internal: got {X.shape[0]} samples, expected {len(t_samp)}")
    X[-1] = x_end
    dte_all = sys.delta_arr(t_samp, X)
    ends = [dte_all[0], dte_all[-1]]
    dte_min = float(min(extrema + ends))
    dte_max = float(max(extrema + ends))

    b = sys.b
    if -1 in visits:
        regime_v = "double-sided"
    elif 0 in visits and 1 in visits:
        regime_v = "single-sided"
    elif visits == {1}:
        regime_v = "no-impact"
    else:
        regime_v = "no-contact"
    regime_x = classify_regime(dte_min, dte_max, b) if b > 0 else regime_v
    if b > 0 and regime_x != regime_v:
        # only a tangency (an extremum on a surface within rounding) may disagree
        gap = min(abs(dte_min - b), abs(dte_min + b), abs(dte_max - b))
        if gap > 1e-12 * sys.dscale:
            raise RuntimeError(f"internal: regime from visits {regime_v} != from extremes {regime_x}")

    red = list(sys.reduced)
    Xp = sys.to_physical(X)
    return SimpleNamespace(
        t_s=t_samp[:-1],
        x=Xp[:-1],
        dte_m=dte_all[:-1],
        dte_min_m=dte_min,
        dte_max_m=dte_max,
        regime=regime_v,
        impacts_per_period={"drive": len(entries["drive"]) / n_win,
                            "back": len(entries["back"]) / n_win},
        impact_times_s={"drive": np.array(entries["drive"]), "back": np.array(entries["back"])},
        poincare=Xp[::spp].copy(),
        state_scale=np.max(np.abs(Xp), axis=0),
        poincare_reduced=X[::spp][:, red].copy(),
        reduced_scale=np.maximum(np.max(np.abs(X[:, red]), axis=0), sys.scale[red]),
        poincare_t=t_samp[::spp].copy(),
        extrema_t_s=np.array(ext_t),
        extrema_m=np.array(extrema),
        regions_visited=sorted(visits),
        transient_s=t_tr,
        mesh_period_s=T,
        margin=dte_margin(dte_min, dte_max, b),
        x_end=sys.to_physical(x_end),
        t_end=t_end,
        region_end=region_end,
        n_segments=integ.n_segments,
        n_redo=integ.n_redo,
        n_spurious=integ.n_spurious,
        nfev=integ.nfev,
    )


def reference_run(p, t_transient_s, n_window_periods, samples_per_period=32,
                  mesh_damping="always", rtol=RTOL, atol=None, max_step=None, x0=None):
    """Integrate eq. (6) from x0 at t = 0 (default: static_state, rest at the static
    equilibrium at e = em; free shafts: see static_state).

    The transient lasts round(t_transient_s / T) mesh periods; the window then spans
    n_window_periods mesh periods.  Region by region DOP853 (``solve_ivp``, rtol 1e-12), with
    event-located switches and grazing crossings (module docstring).

    Free shafts (kt1 = kt2 = 0): angles are reported in the frame theta2 = 0 (the rigid
    rotation removed), rates as they are (with ct1 = ct2 = 0 and unbalanced torques
    they grow: the pair accelerates as a whole).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    t_transient_s : float
        Transient (s), rounded to whole mesh periods.
    n_window_periods : int
        Mesh periods in the window (≥ 1).
    samples_per_period : int
        Samples per mesh period in the window (≥ 1).
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).

    rtol : float
        Relative tolerance of DOP853.  Default ``RTOL`` = 1e-12.
    atol : array_like, optional
        (4,) absolute tolerances of [theta1, theta2, theta1', theta2']; default RTOL·STATE_SCALE.
    max_step : float, optional
        Largest DOP853 step (s); default T/4.
    x0 : array_like, optional
        (4,) start state at t = 0 (rad, rad/s); default :func:`static_state`.

    Returns
    -------
    SimpleNamespace
        t_s ``(n_window*spp,)``, x (n x 4), dte_m (n,) sampled at samples_per_period per mesh
        period with ``t_s[0] = N_tr*T``; dte_min_m / dte_max_m: exact extremes in the window
        (from d(delta)/dt = 0 events and the window ends); regime (from the regions
        visited in the window); impacts_per_period {"drive", "back"}: entries into
        delta > b / delta < -b per mesh period in the window (impact_times_s: the entry
        times); poincare ((n_window+1) x 4
        states at ``t_s[0] + j*T``, j = 0..n_window); poincare_t; transient_s; mesh_period_s;
        state_scale (max |x_c| over the window, for reference_period); regions_visited;
        margin (see dte_margin); extrema_t_s / extrema_m (every d(delta)/dt = 0 in the
        window: times and delta values); n_segments; n_redo (grazing crossings located from an
        extremum beyond the surface); n_spurious (event roots on the surface just crossed,
        rejected: see _Integrator.advance); nfev; poincare_reduced / reduced_scale (the
        reduced state: x itself for grounded shafts; free shafts [y, y', theta2'] with
        y = rb1 theta1 - rb2 theta2, or [y, y'] if ct1 = ct2 = 0: use these with
        reference_period); x_end, t_end, region_end: the state, time and region at the end.
        SI units: s, rad, rad/s, m.

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
        Also n_window_periods or samples_per_period < 1.
    RuntimeError
        The integration fails or stalls (repeated switches without progress).

    References
    ----------
    E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, 2nd ed.,
    Springer (1993): the DOP853 method of ``scipy.integrate.solve_ivp``.
    """
    sys = _System(p, mesh_damping)
    z0 = sys.to_internal(static_state(sys.q) if x0 is None else x0)
    atol_i = None if atol is None else sys.atol_internal(atol)
    if atol is None and not sys.free:
        atol_i = ATOL
    return _run(sys, z0, t_transient_s, n_window_periods, samples_per_period, rtol, atol_i, max_step)


def _sdof_system(p=None, nondim=None, mesh_damping="always"):
    if (p is None) == (nondim is None):
        raise ValueError("give exactly one of p (gear-pair parameters) or nondim")
    if nondim is not None:
        unknown = set(nondim) - {"zeta", "F", "er_over_b", "Omega", "phi", "contact_ratio", "km_var"}
        if unknown:
            raise KeyError(f"unknown nondim parameter(s) {sorted(unknown)}")
        d = dict(phi=0.0, contact_ratio=1.6, km_var=0.0)
        d.update(nondim)
        return _SdofSystem(1.0, 2.0 * d["zeta"], 1.0, 1.0, d["F"], d["er_over_b"], d["Omega"],
                           d["phi"], d["contact_ratio"], d["km_var"], mesh_damping)
    q = _params(p)
    s = sdof_parameters(q)
    return _SdofSystem(s["m_e"], s["c_m"], s["k_m"], s["b"], s["F_m"], q["er"], s["omega"],
                       q["phi"], q["contact_ratio"], q["km_var"], mesh_damping)


def reference_sdof(p, t_transient_s, n_window_periods, samples_per_period=32,
                   mesh_damping="always", rtol=RTOL, atol=None, x0=None, nondim=None):
    """The SDOF gear pair m_e delta'' + c_m delta' + k_m f(delta) = F_m - m_e e''(t).

    Physical (p: gear-pair parameters; the exact reduction of the free-shaft pair with
    ct1 = ct2 = 0, see sdof_parameters; time in s, state [delta, delta'] in m, m/s,
    e''(t) = -er w^2 sin(w t + phi)) or, with p=None and nondim={"zeta", "F",
    "er_over_b", "Omega"[, "phi", "contact_ratio", "km_var"]}, the dimensionless
    x'' + 2 zeta x' + f(x) = F + (e_r/b) Omega^2 sin(Omega tau + phi) with x = delta/b,
    tau = w_n t (then every "_s" and "_m" field is in tau and in units of b).
    Starts from x0 (default: the static deflection of the mean load with the gears at
    rest, delta' = -e'(0) = -er w cos(phi): the start of reference_run for free shafts).
    Same result fields as reference_run (x = [delta, delta'], no Floquet extras).
    An independent model (its own region matrices) sharing only the event-located
    integrator with reference_run.

    Parameters
    ----------
    p : dict or None
        Gear-pair parameters (as :func:`reference_run`), or None with ``nondim``.
    t_transient_s : float
        Transient (s, or tau), rounded to whole forcing periods.
    n_window_periods : int
        Forcing periods in the window (≥ 1).
    samples_per_period : int
        Samples per forcing period (≥ 1).
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact.
    rtol : float
        Relative tolerance of DOP853.
    atol : array_like, optional
        (2,) absolute tolerances; default rtol times the state's scale.
    x0 : array_like, optional
        (2,) [delta, delta'] at t = 0.
    nondim : dict, optional
        The dimensionless parameters (exactly one of ``p`` and ``nondim``).

    Returns
    -------
    SimpleNamespace
        The fields of :func:`reference_run`.

    Raises
    ------
    KeyError
        An unknown parameter in ``p`` or ``nondim``.
    ValueError
        Both or neither of ``p`` and ``nondim``; m, k, w ≤ 0 or c, b < 0; a bad contact_ratio,
        km_var or mesh_damping.
    RuntimeError
        The integration fails or stalls.
    """
    sys = _sdof_system(p, nondim, mesh_damping)
    if x0 is None:
        x0 = np.array([_delta_for_force(sys.F, sys.k, sys.b), -sys.er_f * sys.w * math.cos(sys.phi)])
    return _run(sys, sys.to_internal(x0), t_transient_s, n_window_periods, samples_per_period,
                rtol, atol, None)


# ----------------------------------------------------------------------------- Floquet
def _saltation(sys, t, x, old, new):
    """Saltation matrix at delta = +-b for a vector field that jumps there.

    S = I + (f_new - f_old) n^T / (n^T f_old + dh/dt), h = delta -+ b,
    n = grad delta, dh/dt = -e'(t); the denominator is d(delta)/dt.
    Identity when the vector field is continuous (mesh damping always on).
    """
    st = sys.stage_at(t)

    def f(r):
        A, c0, cs, cc = sys.mats[(r, st)]
        psi = sys.w * t + sys.phi
        return A @ x + c0 + cs * math.sin(psi) + cc * math.cos(psi)

    f_old, f_new = f(old), f(new)
    n = np.zeros(sys.n)
    n[0] = sys.da if hasattr(sys, "da") else 1.0
    if sys.n == 4:
        n[1] = -sys.db
    den = sys.ddelta(t, x)
    return np.eye(sys.n) + np.outer(f_new - f_old, n) / den


def _propagate_var(sys, x0, t0, t1, Phi0=None, max_step=None):
    """State and fundamental matrix over [t0, t1] (internal coordinates)."""
    n = sys.n
    integ = _Integrator(sys, max_step=max_step, atol=ATOL if isinstance(sys, _System) and not sys.free else None)
    y = np.concatenate([np.asarray(x0, float)[:n], (np.eye(n) if Phi0 is None else Phi0).ravel()])
    region = sys.region_of(t0, y[:n])
    use_salt = sys.mesh_damping == "contact"

    def on_switch(t, yy, old, new):
        if not use_salt:
            return None
        S = _saltation(sys, t, yy[:n], old, new)
        out = yy.copy()
        out[n:] = (S @ yy[n:].reshape(n, n)).ravel()
        return out

    y_end, region_end, _ = integ.advance(y, t0, t1, region, var=True, on_switch=on_switch)
    return y_end[:n], y_end[n:].reshape(n, n)


def reference_floquet(p, x0_on_orbit, t0, k, mesh_damping="always"):
    """Floquet multipliers of the period-k orbit through x0_on_orbit at time t0.

    Integrates the state and the variational equations Phi' = A_region Phi over
    k mesh periods (A is constant per region and stiffness stage; no saltation is
    needed with mesh damping always on since the vector field is continuous at
    delta = +-b, nor at the stiffness-stage switches, which are fixed in time; with
    mesh_damping="contact" the saltation matrix is applied at each contact switch).

    Free shafts: the multipliers and the monodromy are those of the reduced system
    (z = [y, y', theta2'], or [y, y'] if ct1 = ct2 = 0, y = rb1 theta1 - rb2 theta2):
    the rigid angle (and with ct1 = ct2 = 0 the rigid rate) never feeds back, and would
    only add multipliers exactly 1.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    x0_on_orbit : array_like
        (4,) physical state on the orbit at t0 (rad, rad/s).
    t0 : float
        Its time (s).
    k : int
        The period in mesh periods.
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).


    Returns
    -------
    SimpleNamespace
        multipliers (sorted by |mu| descending), lle_per_s =
        log|mu_max| / (k T) (1/s), monodromy, closure = |x(t0+kT) - x0| scaled by STATE_SCALE,
        reduced (indices of the state components used).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    RuntimeError
        The integration fails or stalls.
    """
    sys = _System(p, mesh_damping)
    k = int(k)
    z0 = sys.to_internal(x0_on_orbit)
    z_end, M = _propagate_var(sys, z0, float(t0), float(t0) + k * sys.T)
    red = list(sys.reduced)
    M = M[np.ix_(red, red)]
    mu = np.linalg.eigvals(M)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    lle = math.log(abs(mu[0])) / (k * sys.T)
    closure = float(np.max(np.abs(z_end[red] - z0[red]) / sys.scale[red]))
    return SimpleNamespace(multipliers=mu, lle_per_s=lle, monodromy=M, closure=closure,
                           reduced=tuple(red))


def reference_lle(p, x0, t0, n_periods, mesh_damping="always"):
    """Lyapunov spectrum by QR (Benettin) re-orthonormalisation every mesh period.

    For orbits that are not periodic (no Floquet multipliers).  The QR is done in
    the scaled coordinates z = D^-1 x, D = diag(1, 1, w0, w0) with w0 the lowest
    in-contact natural frequency (rad/s), so that the Euclidean norm is energy-like
    and finite-time estimates converge fast (exponents are invariant under this
    constant change of coordinates).
    Free shafts: the spectrum of the reduced system (3 exponents, or 2 if ct1 = ct2 = 0;
    see reference_floquet).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    x0 : array_like
        (4,) physical start state at t0 (rad, rad/s).
    t0 : float
        Start time (s).
    n_periods : int
        Mesh periods averaged over.
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).


    Returns
    -------
    SimpleNamespace
        spectrum_per_s (4, descending; 1/s), lle_per_s, lle_half_per_s (second half only: a
        convergence check), x_end, t_end; grounded shafts also log_r_per_period (n_periods, 4).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    RuntimeError
        The integration fails or stalls.

    References
    ----------
    G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, Meccanica 15, 9-20 and 21-30 (1980).
    """
    sys = _System(p, mesh_damping)
    if sys.free:
        return _lle_qr(sys, sys.to_internal(x0), float(t0), int(n_periods))
    w0 = _lowest_natural_rad_s(sys.q)
    D = np.diag([1.0, 1.0, w0, w0])
    Dinv = np.diag([1.0, 1.0, 1.0 / w0, 1.0 / w0])
    x = np.asarray(x0, float)[:4].copy()
    t = float(t0)
    Q = np.eye(4)
    n = int(n_periods)
    logs = np.zeros((n, 4))
    for j in range(n):
        x, Phi = _propagate_var(sys, x, t, t + sys.T, Phi0=D @ Q)
        t += sys.T
        Q, R = np.linalg.qr(Dinv @ Phi)
        sgn = np.sign(np.diag(R))
        Q = Q * sgn
        logs[j] = np.log(np.abs(np.diag(R)))
    spec = logs.sum(axis=0) / (n * sys.T)
    half = logs[n // 2:].sum(axis=0) / ((n - n // 2) * sys.T)
    order = np.argsort(-spec)
    return SimpleNamespace(spectrum_per_s=spec[order], lle_per_s=float(spec[order][0]),
                           lle_half_per_s=float(half[order][0]), x_end=x, t_end=t,
                           log_r_per_period=logs[:, order])


def _lle_qr(sys, z, t, n):
    """Benettin QR on the reduced state of any system (internal coordinates)."""
    red = list(sys.reduced)
    Dr = np.diag(sys.scale[red] / sys.scale[red][0])
    Dinv = np.linalg.inv(Dr)
    m = len(red)
    Q = np.eye(m)
    logs = np.zeros((n, m))
    for j in range(n):
        z, Phi = _propagate_var(sys, z, t, t + sys.T)
        t += sys.T
        Q, R = np.linalg.qr(Dinv @ Phi[np.ix_(red, red)] @ Dr @ Q)
        Q = Q * np.sign(np.diag(R))
        logs[j] = np.log(np.abs(np.diag(R)))
    spec = logs.sum(axis=0) / (n * sys.T)
    half = logs[n // 2:].sum(axis=0) / ((n - n // 2) * sys.T)
    order = np.argsort(-spec)
    return SimpleNamespace(spectrum_per_s=spec[order], lle_per_s=float(spec[order][0]),
                           lle_half_per_s=float(half[order][0]), x_end=sys.to_physical(z), t_end=t)


def reference_sdof_lle(p, x0, t0, n_periods, mesh_damping="always", nondim=None):
    """Lyapunov spectrum (2 exponents, QR/Benettin every forcing period) of the SDOF
    gear pair (see reference_sdof; with nondim the exponents are per unit tau).

    Parameters
    ----------
    p : dict or None
        Gear-pair parameters, or None with ``nondim``.
    x0 : array_like
        (2,) [delta, delta'] at t0.
    t0 : float
        Start time (s, or tau).
    n_periods : int
        Forcing periods averaged over.
    mesh_damping : {"always", "contact"}

    nondim : dict, optional
        The dimensionless parameters (:func:`reference_sdof`).

    Returns
    -------
    SimpleNamespace
        spectrum_per_s (2, descending), lle_per_s, lle_half_per_s, x_end, t_end.

    Raises
    ------
    KeyError, ValueError
        As :func:`reference_sdof`.
    """
    sys = _sdof_system(p, nondim, mesh_damping)
    return _lle_qr(sys, sys.to_internal(x0), float(t0), int(n_periods))


def reference_lle_two_trajectories(p, x0, t0, n_periods, d0=1e-8, renorm_periods=1,
                                   mesh_damping="always", nondim=None, sdof=None, rtol=RTOL):
    """Largest Lyapunov exponent from two nearby trajectories (Benettin et al. 1976/1980,
    the original two-trajectory method; also Wolf et al. 1985).

    A fiducial trajectory from x0 at t0 and a companion displaced by d0 (relative, in
    the scaled norm |dz_c| / scale_c of the reduced state) are integrated side by side
    with the full nonlinear flow (no variational equations: an independent check of the
    tangent-space QR estimates).  Every renorm_periods forcing periods the separation
    d is measured, log(d/d0) accumulated and the companion reset to distance d0 along
    the current separation direction.  LLE = sum log(d_j/d0) / (total time).

    System: nondim given -> dimensionless SDOF (exponent per unit tau); sdof=True ->
    physical SDOF of p; else eq. (6) with p (the reduced state for free shafts).

    Parameters
    ----------
    p : dict or None
        Gear-pair parameters (None with ``nondim``).
    x0 : array_like
        Start state (physical; the SDOF: [delta, delta']).
    t0 : float
        Start time (s, or tau).
    n_periods : int
        Forcing periods in all; at least 2 renormalisations.
    d0 : float
        Relative initial separation in the scaled norm.
    renorm_periods : int
        Forcing periods between renormalisations.
    mesh_damping : {"always", "contact"}

    nondim : dict, optional
        The dimensionless SDOF parameters.
    sdof : bool, optional
        True: the physical SDOF of ``p``.
    rtol : float
        Relative tolerance of DOP853.

    Returns
    -------
    SimpleNamespace
        lle (per s or per tau), lle_half (second half only), logs (per renormalisation), x_end,
        t_end.

    Raises
    ------
    ValueError
        Fewer than 2 renormalisations, or bad parameters.
    RuntimeError
        A separation that is zero or non-finite, or a failed integration.

    References
    ----------
    G. Benettin, L. Galgani, J.-M. Strelcyn, "Kolmogorov entropy and numerical experiments",
    Phys. Rev. A 14, 2338-2345 (1976); A. Wolf, J. B. Swift, H. L. Swinney, J. A. Vastano,
    "Determining Lyapunov exponents from a time series", Physica D 16, 285-317 (1985).
    """
    if nondim is not None or sdof:
        sys = _sdof_system(p, nondim, mesh_damping)
    else:
        sys = _System(p, mesh_damping)
    red = list(sys.reduced)
    sc = sys.scale[red]
    z = sys.to_internal(x0)
    t = float(t0)
    rng = np.random.default_rng(12345)
    u = rng.normal(size=len(red))
    u /= np.linalg.norm(u)
    zc = z.copy()
    zc[red] += d0 * u * sc
    n_ren = int(n_periods) // int(renorm_periods)
    if n_ren < 2:
        raise ValueError("n_periods must cover at least 2 renormalisations")
    span = int(renorm_periods) * sys.T
    atol = sys.scale * rtol
    logs = np.zeros(n_ren)

    def flow(zz, ta, tb):
        reg = sys.region_of(ta, zz)
        zz = sys.place_in_region(ta, zz, reg)
        out, _, _ = _Integrator(sys, rtol=rtol, atol=atol).advance(zz, ta, tb, reg)
        return out

    for j in range(n_ren):
        z1 = flow(z, t, t + span)
        zc1 = flow(zc, t, t + span)
        t += span
        dz = (zc1[red] - z1[red]) / sc
        d = float(np.linalg.norm(dz))
        if not (d > 0 and np.isfinite(d)):
            raise RuntimeError(f"two-trajectory LLE: separation {d} at t={t}")
        logs[j] = math.log(d / d0)
        z = z1
        zc = z1.copy()
        zc[red] += (d0 / d) * dz * sc
    lle = logs.sum() / (n_ren * span)
    half = logs[n_ren // 2:].sum() / ((n_ren - n_ren // 2) * span)
    return SimpleNamespace(lle=float(lle), lle_half=float(half), logs=logs,
                           x_end=sys.to_physical(z), t_end=t)


def _lowest_natural_rad_s(q):
    A = region_matrices(q, 1)[0]
    K = -A[2:, :2]
    lam = np.linalg.eigvals(K)
    return float(np.sqrt(np.min(np.abs(lam))))


def natural_frequencies_hz(p, region=1):
    """Undamped natural frequencies (Hz) of the linear system of `region` (free shafts:
    one of them is the rigid-body mode, 0).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    region : {1, 0, -1}
        Contact state: 1 (drive-side contact, the default), 0 (teeth apart), -1 (back side).

    Returns
    -------
    numpy.ndarray
        (2,) frequencies, ascending (Hz).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    A = region_matrices(p, region)[0]
    lam = np.sort(np.abs(np.linalg.eigvals(-A[2:, :2])))
    return np.sqrt(lam) / (2 * math.pi)


def reference_flow(p, x0, t0, t1, mesh_damping="always"):
    """State at t1 of the trajectory through x0 at t0 (region-by-region DOP853).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    x0 : array_like
        (4,) physical state at t0 (rad, rad/s).
    t0, t1 : float
        Start and end time (s).
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).


    Returns
    -------
    numpy.ndarray
        (4,) physical state at t1 (free shafts: in the frame theta2 = 0).

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    RuntimeError
        The integration fails or stalls.
    """
    sys = _System(p, mesh_damping)
    x = sys.to_internal(x0)
    region = sys.region_of(float(t0), x)
    integ = _Integrator(sys, atol=None if sys.free else ATOL)
    x_end, _, _ = integ.advance(x, float(t0), float(t1), region)
    return sys.to_physical(x_end)


def reference_torque_run(p, x0, knot_t_s, T1_knots, T2_knots, samples_per_period=32,
                         mesh_damping="always"):
    """Eq. (6) from x0 at t = knot_t_s[0] with input torques linear in time between knots.

    T1(t), T2(t) interpolate (knot_t_s, T1_knots), (knot_t_s, T2_knots); p's own T1, T2 are
    replaced by them.  The ramp enters the right-hand side as
    [0, 0, (T1(t) - T1)/I1, -(T2(t) - T2)/I2]; each knot interval is one DOP853 run (the
    right-hand side is smooth inside it).  Samples every mesh period / samples_per_period
    from the first knot (the sample at each interval's end belongs to the next).

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    x0 : array_like
        (4,) physical state at knot_t_s[0] (rad, rad/s).
    knot_t_s : array_like
        (K,) increasing knot times (s), K ≥ 2.
    T1_knots, T2_knots : array_like
        (K,) input and output torques at the knots (N·m).
    samples_per_period : int
        Samples per mesh period.
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).


    Returns
    -------
    SimpleNamespace
        t_s, x (physical), dte_m at the samples; dte_min_m, dte_max_m
        (exact extremes: d(delta)/dt = 0 events and the ends); impacts {"drive", "back"}: entries
        into delta > b / delta < -b; x_end.

    Raises
    ------
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
        Also knots not increasing or of different lengths.
    RuntimeError
        The integration fails or stalls.
    """
    sys = _System(p, mesh_damping)
    q = sys.q
    tk = np.asarray(knot_t_s, dtype=float)
    T1k = np.asarray(T1_knots, dtype=float)
    T2k = np.asarray(T2_knots, dtype=float)
    if tk.ndim != 1 or tk.size < 2 or T1k.shape != tk.shape or T2k.shape != tk.shape or np.any(np.diff(tk) <= 0):
        raise ValueError("knot_t_s increasing, T1_knots and T2_knots of its length (>= 2)")
    e3 = np.array([0.0, 0.0, 1.0 / q["I1"], 0.0])
    e4 = np.array([0.0, 0.0, 0.0, -1.0 / q["I2"]])
    if sys.free:
        e3, e4 = sys.Sinv @ e3, sys.Sinv @ e4
    T1_0, T2_0 = q["T1"], q["T2"]

    def with_ramp(base):
        def rhs(t, x):
            return base(t, x) + (np.interp(t, tk, T1k) - T1_0) * e3 + (np.interp(t, tk, T2k) - T2_0) * e4
        return rhs

    sys.rhs = {key: with_ramp(f) for key, f in sys.rhs.items()}
    x = sys.to_internal(x0)
    t = float(tk[0])
    region = sys.region_of(t, x)
    x = sys.place_in_region(t, x, region)
    integ = _Integrator(sys, atol=None if sys.free else ATOL)
    h = sys.T / int(samples_per_period)
    n_samples = int(math.floor((tk[-1] - tk[0]) / h * (1 + 1e-12)))
    t_samp = tk[0] + h * np.arange(n_samples + 1)
    entries = {"drive": 0, "back": 0}
    extrema = [sys.delta(t, x)]

    def on_switch(tt, xx, old, new):
        if new == 1:
            entries["drive"] += 1
        elif new == -1:
            entries["back"] += 1

    def on_ext(tt, yy, reg):
        extrema.append(sys.delta(tt, yy[: sys.n]))

    X = [x.copy()]
    for j in range(tk.size - 1):
        t1 = float(tk[j + 1])
        pts = t_samp[(t_samp > t + 1e-12 * sys.T) & (t_samp < t1 - 1e-12 * sys.T)]
        x, region, samp = integ.advance(x, t, t1, region, t_eval=pts if len(pts) else None,
                                        on_switch=on_switch, on_extremum=on_ext)
        if len(pts):
            X.append(samp)
        X.append(x[None, :].copy())  # the knot itself (a sample when it lies on the grid)
        t = t1
    ts = np.concatenate([[tk[0]]] + [np.concatenate([t_samp[(t_samp > a + 1e-12 * sys.T) & (t_samp < b - 1e-12 * sys.T)], [b]])
                                     for a, b in zip(tk[:-1], tk[1:])])
    Xa = np.vstack(X)
    keep = np.isclose(((ts - tk[0]) / h), np.round((ts - tk[0]) / h), rtol=0, atol=1e-6)
    dte = sys.delta_arr(ts, Xa)
    extrema.append(dte[-1])
    return SimpleNamespace(t_s=ts[keep], x=sys.to_physical(Xa[keep]), dte_m=dte[keep], dte_min_m=float(min(extrema)),
                           dte_max_m=float(max(extrema)), impacts=entries, x_end=sys.to_physical(x))


# ----------------------------------------------------------------- periodic orbits, grazing
def linear_orbit_state(p, region=1, t=0.0, mesh_damping="always"):
    """State at t on the steady harmonic orbit of the linear system of `region` (the
    no-impact orbit for region 1 when it never leaves delta > b; constant km only).

    x(t) = x_c + Im(X exp(i psi)), psi = w t + phi, x_c = -A^-1 c0,
    X = (i w I - A)^-1 (cs + i cc).  Also returns the DTE mean and amplitude.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    region : {1, 0, -1}
        Contact state.
    t : float
        Time (s).
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).


    Returns
    -------
    SimpleNamespace
        x (4,) state at t (rad, rad/s), dte_mean_m, dte_amplitude_m (m).

    Raises
    ------
    ValueError
        km_var ≠ 0 or a free shaft (kt1 = 0 or kt2 = 0); or bad parameters.
    """
    q = _params(p)
    if q["km_var"] != 0:
        raise ValueError("linear_orbit_state needs km_var = 0 (a constant-coefficient system)")
    if q["kt1"] == 0 or q["kt2"] == 0:
        raise ValueError("linear_orbit_state needs grounded shafts (kt1 > 0 and kt2 > 0)")
    A, c0, cs, cc = region_matrices(q, region, mesh_damping)
    w = _omega(q)
    xc = -np.linalg.solve(A, c0)
    X = np.linalg.solve(1j * w * np.eye(4) - A, cs + 1j * cc)
    psi = w * t + q["phi"]
    x = xc + np.imag(X * np.exp(1j * psi))
    nvec = np.array([q["rb1"], -q["rb2"], 0.0, 0.0])
    D = nvec @ X - q["er"] * np.exp(0j)
    return SimpleNamespace(x=x, dte_mean_m=float(nvec @ xc - q["em"]), dte_amplitude_m=float(abs(D)))


def reference_orbit(p, k=1, x_guess=None, t0=0.0, mesh_damping="always", tol=1e-12,
                    max_iter=40):
    """Period-k orbit through the Poincare section t = t0 (mod T) by Newton shooting.

    Solves P^k(x) = x on the reduced state with the monodromy matrix from the
    variational equations (saltation for mesh_damping="contact").  Converged when the
    scaled step |dx_c| / scale_c <= tol.  x_guess: default the harmonic region-1
    orbit (grounded, km_var = 0) else static_state.  Steps larger than 1e3 scale units are
    damped.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    k : int
        The period in mesh periods.
    x_guess : array_like, optional
        (4,) physical start of Newton at t0.
    t0 : float
        Section time (s).
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).

    tol : float
        Convergence on the scaled step.
    max_iter : int
        Newton iterations at most.

    Returns
    -------
    SimpleNamespace
        x (on the orbit at t0, physical), multipliers (by |mu|, descending), iterations,
        residual (the last scaled step).

    Raises
    ------
    RuntimeError
        Newton did not converge within max_iter, or the integration failed.
    KeyError
        An unknown parameter.
    ValueError
        contact_ratio not in (1, 2), km_var not in [0, 1/(contact_ratio − 1)), a negative kt1, kt2,
        ct1, ct2 or cm (and, where the system is built, a negative backlash_m or a bad
        ``mesh_damping``).
    """
    sys = _System(p, mesh_damping)
    if x_guess is None:
        try:
            x_guess = linear_orbit_state(sys.q, 1, t0, mesh_damping).x
        except ValueError:
            x_guess = static_state(sys.q)
    z = sys.to_internal(x_guess)
    red = list(sys.reduced)
    sc = sys.scale[red]
    kT = int(k) * sys.T
    step = np.inf
    for it in range(1, max_iter + 1):
        z1, M = _propagate_var(sys, z, float(t0), float(t0) + kT)
        Mr = M[np.ix_(red, red)]
        r = z1[red] - z[red]
        dz = np.linalg.solve(Mr - np.eye(len(red)), -r)
        lim = 1.0
        big = np.max(np.abs(dz) / sc)
        if big > 1e3:           # damp wild steps (far from the orbit)
            lim = 1e3 / big
        z[red] = z[red] + lim * dz
        step = float(np.max(np.abs(lim * dz) / sc))
        if step <= tol:
            break
    else:
        raise RuntimeError(f"reference_orbit: Newton did not converge (last step {step:.2e})")
    mu = np.linalg.eigvals(Mr)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    return SimpleNamespace(x=sys.to_physical(z), multipliers=mu, iterations=it, residual=step)


def grazing_backlash(p, flank="drive", k=1, b_bracket=None, mesh_damping="always",
                     x_guess=None, xtol_rel=1e-13):
    """Backlash b at which the period-k orbit grazes a flank (an extremum of delta = +-b).

    flank="drive": delta_min of the no-impact orbit = +b.  Closed form for grounded
    shafts and km_var = 0 (the orbit is the harmonic region-1 orbit; its DTE mean is
    linear in b, its amplitude independent of b); otherwise numeric as below.
    flank="back": delta_min of the (single-sided impacting) orbit = -b, found by brentq
    on b within b_bracket = (b_lo, b_hi) (required) with the orbit from
    reference_orbit at each b and its exact extreme from a one-window reference_run.

    Parameters
    ----------
    p : dict or None
        Parameters by paper symbol (keys of ``PAPER`` and ``EXTENSIONS``, SI units; a
        ``mesh_damping`` key is tolerated); missing keys take the paper's values.
    flank : {"drive", "back"}
        The flank grazed.
    k : int
        The orbit's period in mesh periods.
    b_bracket : tuple of float, optional
        (b_lo, b_hi) (m), bracketing the graze; required unless the closed form applies.
    mesh_damping : {"always", "contact"}
        ``contact``: c_m acts only in contact (the saltation matrix applies at the switches).

    x_guess : array_like, optional
        Start of the first Newton shooting.
    xtol_rel : float
        brentq's tolerance relative to b_hi.

    Returns
    -------
    SimpleNamespace
        b (m), dte_range_m (of the grazing orbit), x (orbit state at
        t = 0), slope (d(delta_min -+ b)/db at the graze).

    Raises
    ------
    ValueError
        A bad flank, a missing b_bracket, or a b_bracket that does not bracket the graze.
    RuntimeError
        Newton shooting or the integration fails.
    """
    q = _params(p)
    if flank not in ("drive", "back"):
        raise ValueError("flank must be 'drive' or 'back'")
    grounded_const = q["kt1"] > 0 and q["kt2"] > 0 and q["km_var"] == 0
    if flank == "drive" and b_bracket is None and grounded_const:
        lo = linear_orbit_state(dict(q, backlash_m=0.0), 1, 0.0, mesh_damping)
        hi = linear_orbit_state(dict(q, backlash_m=1e-5), 1, 0.0, mesh_damping)
        slope = (hi.dte_mean_m - lo.dte_mean_m) / 1e-5
        b = (lo.dte_mean_m - lo.dte_amplitude_m) / (1.0 - slope)
        o = linear_orbit_state(dict(q, backlash_m=b), 1, 0.0, mesh_damping)
        return SimpleNamespace(b=float(b), dte_range_m=2 * o.dte_amplitude_m, x=o.x,
                               slope=float(slope - 1.0))
    if b_bracket is None:
        raise ValueError("b_bracket=(b_lo, b_hi) is needed for this case")
    sign = 1.0 if flank == "drive" else -1.0
    state = {"x": x_guess}

    def h(b):
        qb = dict(q, backlash_m=float(b))
        o = reference_orbit(qb, k, state["x"], 0.0, mesh_damping)
        state["x"] = o.x
        r = reference_run(qb, 0.0, k, 8, mesh_damping, x0=o.x)
        state["rng"] = r.dte_max_m - r.dte_min_m
        return r.dte_min_m - sign * b

    b_lo, b_hi = b_bracket
    hl = h(b_lo)
    x_lo = state["x"]
    hh = h(b_hi)
    if hl * hh > 0:
        raise ValueError(f"b_bracket does not bracket the graze: h({b_lo})={hl:.3e}, h({b_hi})={hh:.3e}")
    state["x"] = x_lo
    b = brentq(h, b_lo, b_hi, xtol=xtol_rel * abs(b_hi), rtol=4 * np.finfo(float).eps)
    h(b)
    return SimpleNamespace(b=float(b), dte_range_m=state["rng"], x=state["x"],
                           slope=float((hh - hl) / (b_hi - b_lo)))


# ------------------------------------------------------------------------------ period
def _poincare_scale(P, scale):
    if scale is None:
        scale = np.maximum(np.max(np.abs(P), axis=0), STATE_SCALE[: P.shape[1]])
    return np.asarray(scale, dtype=float)


def reference_period(poincare, tol=1e-7, scale=None):
    """Smallest k <= 16 such that the Poincare points repeat with period k, else None.

    Component c is divided by scale[c]; default scale = max(max_j |P_jc|, STATE_SCALE_c)
    (pass reference_run(...).state_scale, the largest |x_c| over the whole window, for
    the natural orbit scale: the Poincare value of a rate can be far smaller than its
    amplitude).  Period k if max_j |P_{j+k} - P_j| / scale <= tol for all available j
    (needs at least 2k+1 points).

    Parameters
    ----------
    poincare : array_like
        (n, m) section states, n ≥ 3.
    tol : float
        Tolerance in the scaled norm.
    scale : array_like, optional
        (m,) per-component scale.

    Returns
    -------
    int or None

    Raises
    ------
    ValueError
        poincare not an (n ≥ 3) × m array.
    """
    P = np.asarray(poincare, dtype=float)
    if P.ndim != 2 or P.shape[0] < 3:
        raise ValueError("poincare must be an (n>=3) x m array")
    Z = P / _poincare_scale(P, scale)
    for k in range(1, 17):
        if P.shape[0] < 2 * k + 1:
            break
        if np.max(np.abs(Z[k:] - Z[:-k])) <= tol:
            return k
    return None


def poincare_drift(poincare, k, scale=None):
    """max_j |P_{j+k} - P_j| / scale in the scaled norm of reference_period.

    Parameters
    ----------
    poincare : array_like
        (n, m) section states.
    k : int
        The lag in section points.
    scale : array_like, optional
        (m,) per-component scale (default as :func:`reference_period`).

    Returns
    -------
    float
    """
    P = np.asarray(poincare, dtype=float)
    Z = P / _poincare_scale(P, scale)
    return float(np.max(np.abs(Z[k:] - Z[:-k])))


# ------------------------------------------------------------------------------ cross-check
def crosscheck(pair, res, periods=20):
    """Max |δ_gearstudy − δ_DOP853| / DTE range over `periods` mesh periods of a steady window.

    Both start from the same state (the first window sample of ``res``); this checks
    the propagator, the crossing location and the sampling against an integrator that
    shares no code with it.  ``pair``: a ``gearstudy.gearbox.params.GearPair``; ``res``: its
    ``CaseResult``.

    Parameters
    ----------
    pair : GearPair
        The case's pair.
    res : CaseResult
        Its result from :func:`gearstudy.dynamics.solver.simulate`, with a non-empty window.
    periods : int
        Mesh periods compared (at most the window).

    Returns
    -------
    float
        The largest deviation over the DTE range (dimensionless).
    """
    p = {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}
    sys = _System(p, pair.mesh_damping)
    n = min(len(res.t_s), periods * res.samples_per_section + 1)
    x0 = sys.to_internal(np.array([res.theta1_rad[0], res.theta2_rad[0],
                                   res.dtheta1_rad_s[0], res.dtheta2_rad_s[0]]))
    t = res.t_s[:n]
    region = sys.region_of(float(t[0]), x0)
    x0 = sys.place_in_region(float(t[0]), x0, region)
    integ = _Integrator(sys, atol=None if sys.free else ATOL)
    _, _, samples = integ.advance(x0, float(t[0]), float(t[-1]), region, t_eval=t[1:])
    delta_ref = sys.delta_arr(t[1:], samples)
    span = res.dte_max_m - res.dte_min_m
    return float(np.max(np.abs(res.dte_m[1:n] - delta_ref)) / span)

"""Independent high-accuracy reference integrator for eq. (6) of the paper.

This module deliberately imports nothing else from ``gearstudy``: it is used to verify
the package (tests, regression goldens, the report's cross-check), so it re-derives the
model from the paper with plain numpy/scipy.

Model (SI units), state x = [theta1, theta2, dtheta1, dtheta2]::

    delta = rb1*theta1 - rb2*theta2 - e(t),   e(t) = em + er*sin(w t + phi),
    w = 2*pi*speed_rpm*z1/60
    f(delta) = delta - b (delta > b), 0 (|delta| <= b), delta + b (delta < -b)
    I1 th1'' + ct1 th1' + rb1 cm delta' + kt1 th1 + rb1 km f(delta) =  T1
    I2 th2'' + ct2 th2' - rb2 cm delta' + kt2 th2 - rb2 km f(delta) = -T2

(``delta' = rb1 th1' - rb2 th2' - e'``).  ``mesh_damping="contact"`` switches the
``cm`` term off inside the dead zone.

Method
------
Region by region: the state space is split by the surfaces delta = +b and
delta = -b into region +1 (drive-side contact, delta > b), 0 (dead zone) and -1
(back-side contact, delta < -b).  Inside a region eq. (6) is a linear ODE
``x' = A_r x + c0_r + cs_r sin(psi) + cc_r cos(psi)``, psi = w t + phi, whose right-hand
side is selected by the *region index* (never by a sign test on delta), so nothing
chatters at the switching surface.  Each region is integrated with
``scipy.integrate.solve_ivp(method="DOP853", rtol=1e-12)`` and a terminal event on
the surface(s) bounding it; the run restarts at the event with the neighbour
region's right-hand side.  Non-terminal events on d(delta)/dt = 0 give the exact
DTE extremes and guard against grazing crossings that a step might have skipped
(a segment whose extremum lies on the wrong side of its surface is re-integrated
with a smaller maximum step).

Public API: PAPER, static_equilibrium, reference_run, reference_floquet,
reference_lle, reference_period, reference_flow, poincare_drift, region_matrices,
natural_frequencies_hz, classify_regime, dte_margin, mesh_period_s.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

__all__ = [
    "PAPER",
    "RTOL",
    "ATOL",
    "static_equilibrium",
    "reference_run",
    "reference_floquet",
    "reference_lle",
    "reference_period",
    "reference_flow",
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

RTOL = 1e-12
# Typical magnitudes of the state components (angles ~1e-5 rad, rates ~1e-2 rad/s);
# the absolute tolerance is RTOL times these.
STATE_SCALE = np.array([1e-5, 1e-5, 1e-2, 1e-2])
ATOL = RTOL * STATE_SCALE

_REGIME_NAMES = ("no-impact", "single-sided", "double-sided", "no-contact")


# ----------------------------------------------------------------------------- model
def _params(p):
    q = dict(PAPER)
    if p is not None:
        unknown = set(p) - set(PAPER) - {"mesh_damping"}
        if unknown:
            raise KeyError(f"unknown parameter(s) {sorted(unknown)}")
        q.update(p)
    return q


def mesh_period_s(p):
    q = _params(p)
    return 60.0 / (q["speed_rpm"] * q["z1"])


def _omega(q):
    return 2.0 * math.pi * q["speed_rpm"] * q["z1"] / 60.0


def region_matrices(p, region, mesh_damping="always"):
    """Return (A, c0, cs, cc) with x' = A x + c0 + cs sin(psi) + cc cos(psi) in `region`.

    region: +1 (delta > b), 0 (|delta| <= b), -1 (delta < -b).
    """
    q = _params(p)
    if mesh_damping not in ("always", "contact"):
        raise ValueError("mesh_damping must be 'always' or 'contact'")
    I1, I2, rb1, rb2 = q["I1"], q["I2"], q["rb1"], q["rb2"]
    kt1, kt2, ct1, ct2 = q["kt1"], q["kt2"], q["ct1"], q["ct2"]
    b, em, er = q["backlash_m"], q["em"], q["er"]
    w = _omega(q)
    ke = q["km"] if region != 0 else 0.0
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


class _System:
    """Pre-computed per-region right-hand sides and event functions."""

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
        self.mats = {r: region_matrices(q, r, mesh_damping) for r in (-1, 0, 1)}
        self.rhs = {r: self._make_rhs(*self.mats[r]) for r in (-1, 0, 1)}
        self.rhs_var = {r: self._make_rhs_var(*self.mats[r]) for r in (-1, 0, 1)}

    # -- right-hand sides
    def _make_rhs(self, A, c0, cs, cc):
        w, phi = self.w, self.phi

        def rhs(t, x):
            psi = w * t + phi
            return A @ x + c0 + cs * math.sin(psi) + cc * math.cos(psi)

        return rhs

    def _make_rhs_var(self, A, c0, cs, cc):
        w, phi = self.w, self.phi

        def rhs(t, y):
            psi = w * t + phi
            out = np.empty(20)
            out[:4] = A @ y[:4] + c0 + cs * math.sin(psi) + cc * math.cos(psi)
            out[4:] = (A @ y[4:].reshape(4, 4)).ravel()
            return out

        return rhs

    # -- scalar observables
    def delta(self, t, x):
        return self.rb1 * x[0] - self.rb2 * x[1] - self.em - self.er * math.sin(self.w * t + self.phi)

    def ddelta(self, t, x):
        return self.rb1 * x[2] - self.rb2 * x[3] - self.er * self.w * math.cos(self.w * t + self.phi)

    def delta_arr(self, t, X):
        return self.rb1 * X[:, 0] - self.rb2 * X[:, 1] - self.em - self.er * np.sin(self.w * t + self.phi)

    def ddelta_arr(self, t, X):
        return self.rb1 * X[:, 2] - self.rb2 * X[:, 3] - self.er * self.w * np.cos(self.w * t + self.phi)

    def region_of(self, t, x):
        d = self.delta(t, x)
        if d > self.b:
            return 1
        if d < -self.b:
            return -1
        return 0

    # -- events for a region: list of (func, new_region, kind)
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
        """Nudge theta1 by ulps so that delta lies strictly on the side of `region`.

        The event root is found to ~4 ulp; this guarantees that a re-crossing of the
        same surface right after a restart produces a sign change of the event
        function (the perturbation is ~1e-20 m).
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
            d = self.delta(t, x[:4])
            if ok(d):
                return x
            if region == 0:
                direction = -np.inf if d > b else np.inf
            else:
                direction = toward[region]
            x[0] = np.nextafter(x[0], direction)
        return x


# ------------------------------------------------------------------- static equilibrium
def static_equilibrium(p):
    """Static equilibrium (zero rates) at e = em.  Returns (theta1, theta2).

    Eliminating the angles from the two static equations gives the scalar equation
    delta + km*f(delta)*(rb1^2/kt1 + rb2^2/kt2) - (rb1 T1/kt1 + rb2 T2/kt2 - em) = 0,
    monotone in delta, solved with brentq.
    """
    q = _params(p)
    rb1, rb2, kt1, kt2, km = q["rb1"], q["rb2"], q["kt1"], q["kt2"], q["km"]
    b = q["backlash_m"]
    d_free = rb1 * q["T1"] / kt1 + rb2 * q["T2"] / kt2 - q["em"]
    comp = rb1 ** 2 / kt1 + rb2 ** 2 / kt2

    def f(d):
        if d > b:
            return d - b
        if d < -b:
            return d + b
        return 0.0

    def g(d):
        return d + km * f(d) * comp - d_free

    span = abs(d_free) + b + 1e-9
    lo, hi = -span * 2 - 1e-6, span * 2 + 1e-6
    delta = brentq(g, lo, hi, xtol=1e-22, rtol=4 * np.finfo(float).eps, maxiter=500)
    F = km * f(delta)
    theta1 = (q["T1"] - rb1 * F) / kt1
    theta2 = (-q["T2"] + rb2 * F) / kt2
    return theta1, theta2


# -------------------------------------------------------------------- integrator core
class _Integrator:
    """Region-by-region DOP853 integration with events."""

    def __init__(self, sys, rtol=RTOL, atol=ATOL, max_step=None):
        self.sys = sys
        self.rtol = rtol
        self.atol = np.asarray(atol, dtype=float)
        self.max_step = max_step if max_step is not None else sys.T / 4.0
        self.h = None  # last step size, reused as first_step of the next segment
        self.n_segments = 0
        self.n_redo = 0
        self.nfev = 0

    def _consistent(self, region, ext_y, ext_t):
        """True if all d(delta)/dt = 0 points of a segment lie inside `region`."""
        if len(ext_t) == 0:
            return True
        s = self.sys
        d = s.delta_arr(np.asarray(ext_t), np.asarray(ext_y)[:, :4])
        tol = 1e-13 * (abs(s.b) + s.er + abs(s.em) + 1e-9)
        if region == 1:
            return bool(np.all(d >= s.b - tol))
        if region == -1:
            return bool(np.all(d <= -s.b + tol))
        if s.b == 0:
            return True
        return bool(np.all((d <= s.b + tol) & (d >= -s.b - tol)))

    def advance(self, x, t, t_end, region, t_eval=None, var=False, on_switch=None,
                on_extremum=None):
        """Integrate from (t, x) in `region` to t_end.

        Returns (x_end, region_end, samples) with samples an (m x len(x)) array at the
        t_eval times.  on_switch(t, x_before, old_region, new_region) is called at each
        region change, on_extremum(t, x, region) at each d(delta)/dt = 0.  When
        var=True, x has 20 entries (state + row-major 4x4 fundamental matrix), and
        on_switch may return a replacement state (saltation).
        """
        s = self.sys
        rhs_table = s.rhs_var if var else s.rhs
        atol = self.atol if not var else self._atol_var()
        x = np.array(x, dtype=float)
        samples = []
        te = None if t_eval is None else np.asarray(t_eval, dtype=float)
        ie = 0
        while t_end - t > 1e-15 * max(1.0, abs(t_end)):
            evs, e_ext = s.events_for(region)
            events = [e for e, _ in evs] + [e_ext]
            max_step = self.max_step
            for attempt in range(12):
                first = self.h if self.h is not None else None
                if first is not None:
                    first = min(first, max_step, t_end - t)
                    if first <= 0:
                        first = None
                kw = {}
                if te is not None and ie < len(te):
                    kw["t_eval"] = te[ie:][te[ie:] <= t_end]
                    if len(kw["t_eval"]) == 0:
                        kw.pop("t_eval")
                        kw["dense_output"] = False
                sol = solve_ivp(rhs_table[region], (t, t_end), x, method="DOP853",
                                rtol=self.rtol, atol=atol, events=events,
                                first_step=first, max_step=max_step, **kw)
                self.nfev += sol.nfev
                if sol.status < 0:
                    raise RuntimeError(f"reference integration failed at t={t}: {sol.message}")
                ext_t = sol.t_events[-1]
                ext_y = sol.y_events[-1]
                if self._consistent(region, ext_y, ext_t):
                    break
                # a crossing was skipped inside a step (grazing): refine and redo
                self.n_redo += 1
                max_step = max_step / 8.0
                self.h = None
            self.n_segments += 1
            if "t_eval" not in kw and len(sol.t) >= 2:
                self.h = float(sol.t[-1] - sol.t[-2])
            if "t_eval" in kw:
                m = len(sol.t)
                if m:
                    samples.append(np.asarray(sol.y).T.copy())
                ie += m
            if on_extremum is not None:
                for tt, yy in zip(ext_t, ext_y):
                    on_extremum(tt, yy, region)
            if sol.status == 1:
                fired = [i for i in range(len(evs)) if len(sol.t_events[i])]
                i = min(fired, key=lambda k: sol.t_events[k][0])
                t_new = float(sol.t_events[i][0])
                x_new = np.array(sol.y_events[i][0], dtype=float)
                new_region = evs[i][1]
                if on_switch is not None:
                    repl = on_switch(t_new, x_new, region, new_region)
                    if repl is not None:
                        x_new = repl
                x_new[:4] = s.place_in_region(t_new, x_new[:4], new_region)
                x, t, region = x_new, t_new, new_region
            else:
                x = np.array(sol.y[:, -1], dtype=float) if "t_eval" not in kw else self._final(sol, t_end)
                t = t_end
        out = np.vstack(samples) if samples else np.empty((0, len(x)))
        return x, region, out

    @staticmethod
    def _final(sol, t_end):
        # with t_eval the last column is the last requested sample, not necessarily t_end
        if abs(sol.t[-1] - t_end) <= 1e-15 * max(1.0, abs(t_end)):
            return np.array(sol.y[:, -1], dtype=float)
        raise RuntimeError("internal: t_end must be the last t_eval point")

    def _atol_var(self):
        s = STATE_SCALE
        phi_atol = (RTOL * s[:, None] / s[None, :]).ravel()
        return np.concatenate([self.atol, phi_atol])


# ----------------------------------------------------------------------- classification
def classify_regime(dte_min, dte_max, b):
    """Regime from the DTE extremes (contract definitions)."""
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
    """
    rng = dte_max - dte_min
    d = min(abs(dte_min - b), abs(dte_min + b), abs(dte_max - b))
    if rng <= 0:
        return math.inf
    return d / rng


# ------------------------------------------------------------------------ reference run
def reference_run(p, t_transient_s, n_window_periods, samples_per_period=32,
                  mesh_damping="always", rtol=RTOL, atol=None, max_step=None):
    """Integrate eq. (6) from rest at the static equilibrium (e = em) at t = 0.

    The transient lasts round(t_transient_s / T) mesh periods; the window then spans
    n_window_periods mesh periods.  Returns a SimpleNamespace with

    t_s (n_window*spp,), x (n x 4), dte_m (n,) sampled at samples_per_period per mesh
    period with t_s[0] = N_tr*T; dte_min_m / dte_max_m: exact extremes in the window
    (from d(delta)/dt = 0 events and the window ends); regime (from the regions
    visited in the window); impacts_per_period {"drive", "back"}: entries into
    delta > b / delta < -b per mesh period in the window (impact_times_s: the entry
    times); poincare ((n_window+1) x 4
    states at t_s[0] + j*T, j = 0..n_window); poincare_t; transient_s; mesh_period_s;
    state_scale (max |x_c| over the window, for reference_period); regions_visited;
    margin (see dte_margin); n_segments; n_redo; nfev.
    """
    sys = _System(p, mesh_damping)
    T = sys.T
    n_tr = int(round(t_transient_s / T))
    t_tr = n_tr * T
    n_win = int(n_window_periods)
    if n_win < 1:
        raise ValueError("n_window_periods must be >= 1")
    spp = int(samples_per_period)
    th1, th2 = static_equilibrium(sys.q)
    x = np.array([th1, th2, 0.0, 0.0])
    region = sys.region_of(0.0, x)
    x = sys.place_in_region(0.0, x, region)
    integ = _Integrator(sys, rtol=rtol, atol=ATOL if atol is None else atol, max_step=max_step)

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

    def on_ext(t, yy, reg):
        extrema.append(sys.delta(t, yy[:4]))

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
        raise RuntimeError(f"internal: regime from visits {regime_v} != from extremes {regime_x}")

    return SimpleNamespace(
        t_s=t_samp[:-1],
        x=X[:-1],
        dte_m=dte_all[:-1],
        dte_min_m=dte_min,
        dte_max_m=dte_max,
        regime=regime_v,
        impacts_per_period={"drive": len(entries["drive"]) / n_win,
                            "back": len(entries["back"]) / n_win},
        impact_times_s={"drive": np.array(entries["drive"]), "back": np.array(entries["back"])},
        poincare=X[::spp].copy(),
        state_scale=np.max(np.abs(X), axis=0),
        poincare_t=t_samp[::spp].copy(),
        regions_visited=sorted(visits),
        transient_s=t_tr,
        mesh_period_s=T,
        margin=dte_margin(dte_min, dte_max, b),
        x_end=x_end,
        t_end=t_end,
        region_end=region_end,
        n_segments=integ.n_segments,
        n_redo=integ.n_redo,
        nfev=integ.nfev,
    )


# ----------------------------------------------------------------------------- Floquet
def _saltation(sys, t, x, old, new):
    """Saltation matrix at delta = +-b for a vector field that jumps there.

    S = I + (f_new - f_old) n^T / (n^T f_old + dh/dt), h = delta -+ b,
    n = [rb1, -rb2, 0, 0], dh/dt = -e'(t); the denominator is d(delta)/dt.
    Identity when the vector field is continuous (mesh damping always on).
    """
    def f(r):
        A, c0, cs, cc = sys.mats[r]
        psi = sys.w * t + sys.phi
        return A @ x + c0 + cs * math.sin(psi) + cc * math.cos(psi)

    f_old, f_new = f(old), f(new)
    n = np.array([sys.rb1, -sys.rb2, 0.0, 0.0])
    den = sys.ddelta(t, x)
    return np.eye(4) + np.outer(f_new - f_old, n) / den


def _propagate_var(sys, x0, t0, t1, Phi0=None, max_step=None):
    integ = _Integrator(sys, max_step=max_step)
    y = np.concatenate([np.asarray(x0, float)[:4], (np.eye(4) if Phi0 is None else Phi0).ravel()])
    region = sys.region_of(t0, y[:4])
    use_salt = sys.mesh_damping == "contact"

    def on_switch(t, yy, old, new):
        if not use_salt:
            return None
        S = _saltation(sys, t, yy[:4], old, new)
        out = yy.copy()
        out[4:] = (S @ yy[4:].reshape(4, 4)).ravel()
        return out

    y_end, region_end, _ = integ.advance(y, t0, t1, region, var=True, on_switch=on_switch)
    return y_end[:4], y_end[4:].reshape(4, 4)


def reference_floquet(p, x0_on_orbit, t0, k, mesh_damping="always"):
    """Floquet multipliers of the period-k orbit through x0_on_orbit at time t0.

    Integrates the state and the variational equations Phi' = A_region Phi over
    k mesh periods (A is constant per region; no saltation is needed with mesh
    damping always on since the vector field is continuous at delta = +-b; with
    mesh_damping="contact" the saltation matrix is applied at each switch).
    Returns SimpleNamespace(multipliers (sorted by |mu| descending), lle_per_s =
    log|mu_max| / (k T), monodromy, closure = |x(t0+kT) - x0| scaled by STATE_SCALE).
    """
    sys = _System(p, mesh_damping)
    k = int(k)
    x_end, M = _propagate_var(sys, x0_on_orbit, float(t0), float(t0) + k * sys.T)
    mu = np.linalg.eigvals(M)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    lle = math.log(abs(mu[0])) / (k * sys.T)
    closure = float(np.max(np.abs(x_end - np.asarray(x0_on_orbit)[:4]) / STATE_SCALE))
    return SimpleNamespace(multipliers=mu, lle_per_s=lle, monodromy=M, closure=closure)


def reference_lle(p, x0, t0, n_periods, mesh_damping="always"):
    """Lyapunov spectrum by QR (Benettin) re-orthonormalisation every mesh period.

    For orbits that are not periodic (no Floquet multipliers).  The QR is done in
    the scaled coordinates z = D^-1 x, D = diag(1, 1, w0, w0) with w0 the lowest
    in-contact natural frequency (rad/s), so that the Euclidean norm is energy-like
    and finite-time estimates converge fast (exponents are invariant under this
    constant change of coordinates).  Returns SimpleNamespace(spectrum_per_s (4,
    descending), lle_per_s, lle_half_per_s (second half only: a convergence check)).
    """
    sys = _System(p, mesh_damping)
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
                           lle_half_per_s=float(half[order][0]), x_end=x, t_end=t)


def _lowest_natural_rad_s(q):
    A = region_matrices(q, 1)[0]
    K = -A[2:, :2]
    lam = np.linalg.eigvals(K)
    return float(np.sqrt(np.min(np.abs(lam))))


def natural_frequencies_hz(p, region=1):
    """Undamped natural frequencies (Hz) of the linear system of `region`."""
    A = region_matrices(p, region)[0]
    lam = np.sort(np.abs(np.linalg.eigvals(-A[2:, :2])))
    return np.sqrt(lam) / (2 * math.pi)


def reference_flow(p, x0, t0, t1, mesh_damping="always"):
    """State at t1 of the trajectory through x0 at t0 (region-by-region DOP853)."""
    sys = _System(p, mesh_damping)
    x = np.asarray(x0, float)[:4].copy()
    region = sys.region_of(float(t0), x)
    integ = _Integrator(sys)
    x_end, _, _ = integ.advance(x, float(t0), float(t1), region)
    return x_end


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
    """
    P = np.asarray(poincare, dtype=float)
    if P.ndim != 2 or P.shape[0] < 3:
        raise ValueError("poincare must be an (n>=3) x 4 array")
    Z = P / _poincare_scale(P, scale)
    for k in range(1, 17):
        if P.shape[0] < 2 * k + 1:
            break
        if np.max(np.abs(Z[k:] - Z[:-k])) <= tol:
            return k
    return None


def poincare_drift(poincare, k, scale=None):
    """max_j |P_{j+k} - P_j| / scale in the scaled norm of reference_period."""
    P = np.asarray(poincare, dtype=float)
    Z = P / _poincare_scale(P, scale)
    return float(np.max(np.abs(Z[k:] - Z[:-k])))


# ------------------------------------------------------------------------------ cross-check
def crosscheck(pair, res, periods=20):
    """Max |δ_gearstudy − δ_DOP853| / DTE range over `periods` mesh periods of a steady window.

    Both start from the same state (the first window sample of ``res``); this checks
    the propagator, the crossing location and the sampling against an integrator that
    shares no code with it.  ``pair``: a ``gearstudy.params.GearPair``; ``res``: its
    ``CaseResult``.
    """
    p = {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}
    sys = _System(p, pair.mesh_damping)
    n = min(len(res.t_s), periods * res.samples_per_period + 1)
    x0 = np.array([res.theta1_rad[0], res.theta2_rad[0], res.dtheta1_rad_s[0], res.dtheta2_rad_s[0]])
    t = res.t_s[:n]
    region = sys.region_of(float(t[0]), x0)
    x0 = sys.place_in_region(float(t[0]), x0, region)
    _, _, samples = _Integrator(sys).advance(x0, float(t[0]), float(t[-1]), region, t_eval=t[1:])
    delta_ref = sys.delta_arr(t[1:], samples)
    span = res.dte_max_m - res.dte_min_m
    return float(np.max(np.abs(res.dte_m[1:n] - delta_ref)) / span)

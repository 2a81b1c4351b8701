"""Independent reference integrator for gear trains: region-wise, event-located DOP853.

Like :mod:`gearstudy.reference.pair` (the pair's), this module imports nothing else from
``gearstudy``: it reads a train as the plain mapping of a train file (``Train.as_dict(expanded=True)``
gives it: planetary stages written out as their planets and meshes) and re-derives the model with numpy/scipy, so that it can verify the package.

Model (SI units), bodies q (angles about the nominal rotation), full state y = [q, q̇]::

    M q'' + C q' + K q + Σ_j c_j F_j = T,     F_j = d_j δ_j' + k_j(t) f(δ_j),
    δ_j = c_j·q − e_j(t),   e_j = e_m + e_r sin(ω_j t + φ_j) + Σ_n e_n sin(n ω_j t + φ_n),
    c_j = +rb at the driver, −rb at the driven (or the mesh's ``line`` {body: coefficient})

(the sum over the mesh's ``te_harmonics`` entries {order n, amplitude_m e_n, phase_rad φ_n})

with f the dead zone of half-width b_j, d_j = c_m (or 0 in the gap with ``mesh_damping: contact``)
and k_j(t) the rectangular wave k_m(1 + v(2 − ε)) for the mesh-phase fraction s < ε − 1,
k_m(1 − v(ε − 1)) after (s from ω_j t), or the smooth wave k_m (1 − Σ_n k_n cos(2π n (f_j t − lag_j) + ψ_n))
of the mesh's ``km_harmonics`` {order n, amplitude k_n, phase_rad ψ_n}, evaluated at every t.  Nominal speeds follow from the tooth numbers through
the train (a mesh with a ``carrier`` rolls relative to it); ω_j = 2π |n_driver − n_carrier| z_driver / 60; the fundamental period T0 = 1/gcd(f_j).

Method: each mesh is in one contact state (−1 back flank, 0 gap, +1 drive flank); the
right-hand side is chosen by the states (never by a sign test), and ``solve_ivp(DOP853)`` runs
with a terminal event on every surface δ_j = ±b_j that bounds the current states, restarting in
the neighbour state at each event; wave switches are known instants (integration stops, the
state is continuous).  Non-terminal events on δ̇_j = 0 give the exact extremes; an extremum
beyond a surface of its mesh's state means a step skipped a crossing: that piece is redone with
an eighth of the step.
"""
from __future__ import annotations

import math
from fractions import Fraction
from types import SimpleNamespace

import numpy as np
from scipy.integrate import solve_ivp

RTOL = 1e-12
BACK, GAP, DRIVE = -1, 0, 1
_NAMES = {BACK: "back", GAP: "gap", DRIVE: "drive"}


def _solve_exact(rows, n):
    """The unique solution of an exact linear system (rows [a_1 … a_n | b] of Fractions)."""
    rows = [r[:] for r in rows]
    pivots, r = [], 0
    for col in range(n):
        p = next((i for i in range(r, len(rows)) if rows[i][col] != 0), None)
        if p is None:
            raise ValueError("the nominal speeds are not fixed by the train")
        rows[r], rows[p] = rows[p], rows[r]
        piv = rows[r][col]
        rows[r] = [v / piv for v in rows[r]]
        for i in range(len(rows)):
            if i != r and rows[i][col] != 0:
                f = rows[i][col]
                rows[i] = [v - f * w for v, w in zip(rows[i], rows[r])]
        pivots.append(r)
        r += 1
    if any(row[n] != 0 for row in rows[r:]):
        raise ValueError("the tooth numbers of the train disagree")
    return [rows[i][n] for i in pivots]


class TrainModel:
    """The equations of a train mapping (keys as in a train file).

    M q'' + C q' + K q + Σ_j c_j F_j = T with the dead zone of each mesh (module docstring);
    nominal speeds from the tooth numbers, solved exactly in fractions.

    Parameters
    ----------
    spec : dict
        The plain mapping of a train file (``Train.as_dict(expanded=True)``: planetary stages
        written out as their planets and meshes; SI units).

    Attributes
    ----------
    names : list of str
        Body names, in the file's order (the order of q).
    n : int
        Number of bodies.
    m : int
        Number of meshes.
    mesh_names : list of str
        Mesh names.
    c : numpy.ndarray
        (m, n) line-of-action coefficients: δ_j = c_j·q − e_j (m/rad).
    km, cm, b : numpy.ndarray
        (m,) mesh stiffness (N/m), mesh damping (N·s/m), backlash (m).
    em, er, phi : numpy.ndarray
        (m,) mean and amplitude of the transmission error (m), its phase (rad).
    mesh_hz : numpy.ndarray
        (m,) mesh frequencies (Hz).
    periods : numpy.ndarray
        (m,) mesh periods in T0.
    T0 : float
        The fundamental period 1/gcd(f_j) (s).
    T : numpy.ndarray
        (n,) applied torques (N·m).
    ramp : tuple or None
        (knot times (s), knot torques (K, n) in N·m): torques linear between knots
        (:func:`torque_run`), else None.

    Raises
    ------
    ValueError
        The nominal speeds are not fixed by the train, or its tooth numbers disagree.
    """

    def __init__(self, spec: dict):
        bodies = spec["bodies"]
        self.names = list(bodies)
        n = len(self.names)
        ix = {b: i for i, b in enumerate(self.names)}
        self.n = n
        self.Minv = 1.0 / np.array([float(bodies[b]["inertia"]) for b in self.names])
        self.K0, self.C0 = np.zeros((n, n)), np.zeros((n, n))
        for s in spec.get("shafts") or []:
            a, b = s["between"]
            for mat, v in ((self.K0, float(s["k"])), (self.C0, float(s["c"]))):
                mat[ix[a], ix[a]] += v
                if b != "ground":
                    mat[ix[b], ix[b]] += v
                    mat[ix[a], ix[b]] -= v
                    mat[ix[b], ix[a]] -= v
        self.T = np.zeros(n)
        for b, v in (spec.get("torques") or {}).items():
            self.T[ix[b]] += float(v)
        self.ramp = None   # (knot times, knot torque vectors): T(t) linear between knots (torque_run)
        self.always = spec.get("mesh_damping", "always") == "always"
        ms = spec["meshes"]
        self.m = len(ms)
        self.mesh_names = [m["name"] for m in ms]
        self.c = np.zeros((self.m, n))
        for j, m in enumerate(ms):
            if m.get("line"):  # a general direction vector (planetary meshes): {body: coefficient}
                for body, coef in m["line"].items():
                    self.c[j, ix[body]] += float(coef)
            else:
                self.c[j, ix[m["driver"]]] += float(m["rb_driver"])
                self.c[j, ix[m["driven"]]] -= float(m["rb_driven"])
        get = lambda key, default=None: np.array([float(m.get(key, default)) for m in ms])  # noqa: E731
        self.km, self.cm, self.b = get("km"), get("cm"), get("backlash_m")
        self.em, self.er, self.phi = get("em"), get("er"), get("phi", 0.0)
        self.kv, self.eps = get("km_var", 0.0), get("contact_ratio", 1.6)
        self.lag = get("km_lag", 0.0)   # the wave's lag in mesh periods (planetary meshes: their phasing)
        # the smooth stiffness waves: mesh j's (order, amplitude, phase) terms of km_harmonics
        self.km_terms = [[(int(h["order"]), float(h["amplitude"]), float(h.get("phase_rad", 0.0)))
                          for h in m.get("km_harmonics") or []] for m in ms]
        self.smooth = any(self.km_terms)
        # te_harmonics as terms: term i adds e_n sin(n ω_j t + φ_n) to the mesh j of row i of `self.to_mesh`
        terms = [(j, int(h["order"]), float(h["amplitude_m"]), float(h.get("phase_rad", 0.0)))
                 for j, m in enumerate(ms) for h in m.get("te_harmonics") or []]
        self.to_mesh = np.zeros((len(terms), self.m))
        for i, (j, *_) in enumerate(terms):
            self.to_mesh[i, j] = 1.0
        self.h_order = np.array([t[1] for t in terms], dtype=float)
        self.h_amp = np.array([t[2] for t in terms])
        self.h_phase = np.array([t[3] for t in terms])
        self.h_mesh = np.array([t[0] for t in terms], dtype=int)
        self.scale = self.er + self.h_amp @ self.to_mesh   # the error's amplitude per mesh (tolerances)
        # nominal speeds by the tooth numbers (exact fractions of the speed body's), as one linear
        # system solved exactly: a shaft n_a = n_b; a mesh z_driven n_driven = z_driver n_driver; a
        # mesh with a carrier rolls relative to it, z_driven (n_driven − n_c) = ∓ z_driver
        # (n_driver − n_c) (− external, + internal); ground turns at 0, the speed body at 1
        cols = {b: i for i, b in enumerate(self.names)}
        rows = []

        def equation(terms, rhs=Fraction(0)):
            row = [Fraction(0)] * (n + 1)
            for body, coef in terms:
                if body != "ground":
                    row[cols[body]] += Fraction(coef)
            row[n] = rhs
            rows.append(row)
        equation([(spec["speed"]["body"], 1)], Fraction(1))
        for s_ in spec.get("shafts") or []:
            a, b = s_["between"]
            if b != "ground":
                equation([(a, 1), (b, -1)])
        for m in ms:
            a, b, za, zb = m["driver"], m["driven"], int(m["z_driver"]), int(m["z_driven"])
            if m.get("carrier"):
                sign = 1 if m.get("internal") else -1
                c = m["carrier"]
                equation([(b, zb), (c, -zb), (a, -sign * za), (c, sign * za)])
            else:
                equation([(b, zb), (a, -za)])
        ratio = dict(zip(self.names, _solve_exact(rows, n)))
        ratio["ground"] = Fraction(0)
        rpm = float(spec["speed"]["rpm"])
        teeth = [abs(ratio[m["driver"]] - ratio[m.get("carrier") or "ground"]) * int(m["z_driver"])
                 for m in ms]  # teeth per turn of the speed body (relative to the carrier)
        g = teeth[0]
        for t in teeth[1:]:
            g = Fraction(math.gcd(g.numerator * t.denominator, t.numerator * g.denominator), g.denominator * t.denominator)
        self.mesh_hz = np.array([float(t) * rpm / 60.0 for t in teeth])
        self.periods = np.array([int(t / g) for t in teeth])   # mesh periods in T0
        self.T0 = 60.0 / (float(g) * rpm)
        self.w = 2 * math.pi * self.mesh_hz
        self.h_w = self.h_order * self.w[self.h_mesh]

    # ---- mesh kinematics

    def e_dynamic(self, t):
        """(e_j − e_m, ė_j) at t (scalar, or a column of times).

        Parameters
        ----------
        t : float or numpy.ndarray
            Time (s); a column (k, 1) gives rows (k, m).

        Returns
        -------
        e_m : numpy.ndarray
            The dynamic part of e_j (m).
        e_rate_m_s : numpy.ndarray
            ė_j (m/s).
        """
        ph = self.w * t + self.phi
        e, ed = self.er * np.sin(ph), self.er * self.w * np.cos(ph)
        if len(self.h_amp):
            ph = self.h_w * t + self.h_phase
            e = e + (self.h_amp * np.sin(ph)) @ self.to_mesh
            ed = ed + (self.h_amp * self.h_w * np.cos(ph)) @ self.to_mesh
        return e, ed

    def e(self, t):
        """(e_j, ė_j) at t (m, m/s): :meth:`e_dynamic` plus the mean e_m."""
        e, ed = self.e_dynamic(t)
        return self.em + e, ed

    def delta(self, t, y):
        """(δ_j, δ̇_j) of the state y = [q, q̇] at t (m, m/s)."""
        e, ed = self.e(t)
        return self.c @ y[:self.n] - e, self.c @ y[self.n:] - ed

    def stiffness(self, t):
        """k_j(t): piecewise constant (the stage from the mesh-phase fraction of f_j t − lag_j), or smooth.

        Parameters
        ----------
        t : float
            Time (s).

        Returns
        -------
        numpy.ndarray
            (m,) mesh stiffnesses (N/m).
        """
        s = np.mod(self.mesh_hz * t - self.lag, 1.0)
        two = s < self.eps - 1.0
        k = self.km * np.where(self.kv > 0, np.where(two, 1 + self.kv * (2 - self.eps), 1 - self.kv * (self.eps - 1)),
                               1.0)
        for j, terms in enumerate(self.km_terms):  # k_m (1 − Σ k_n cos(2π n (f t − lag) + ψ_n))
            for order, amplitude, phase in terms:
                k[j] -= self.km[j] * amplitude * math.cos(2 * math.pi * order * (self.mesh_hz[j] * t - self.lag[j]) + phase)
        return k

    def torque(self, t):
        """The applied torques at t: constant, or linear between the knots of a ramp.

        Parameters
        ----------
        t : float
            Time (s).

        Returns
        -------
        numpy.ndarray
            (n,) torques (N·m).
        """
        if self.ramp is None:
            return self.T
        tk, Tk = self.ramp
        return np.array([np.interp(t, tk, Tk[:, i]) for i in range(self.n)])

    def switch_times(self, t0, t1):
        """Stiffness-stage changes in (t0, t1), and a ramp's knots (the right-hand side's kinks).

        Parameters
        ----------
        t0, t1 : float
            The open interval (s).

        Returns
        -------
        list of float
            Sorted times (s).
        """
        out = [float(t) for t in self.ramp[0] if t0 < t < t1] if self.ramp is not None else []
        for j in np.flatnonzero(self.kv > 0):
            f = self.mesh_hz[j]
            for frac in (self.lag[j], self.lag[j] + self.eps[j] - 1.0):
                m0 = math.floor(t0 * f - frac)
                for m in range(m0, m0 + int((t1 - t0) * f) + 3):
                    t = (m + frac) / f
                    if t0 < t < t1:
                        out.append(t)
        return sorted(set(out))

    def rhs(self, states, t_mid):
        """f(t, y) for fixed contact states; the stiffness of the stage holding at t_mid.

        Parameters
        ----------
        states : numpy.ndarray
            (m,) contact state per mesh: −1 back flank, 0 gap, +1 drive flank.
        t_mid : float
            A time inside the piece (s): its rectangular-wave stage (a smooth wave is evaluated at
            every t instead).

        Returns
        -------
        callable
            ``f(t, y)`` for ``solve_ivp``.
        """
        k = self.stiffness(t_mid) * (states != GAP)
        d = np.where(states != GAP, self.cm, self.cm if self.always else 0.0)
        K = self.K0 + (self.c.T * k) @ self.c
        C = self.C0 + (self.c.T * d) @ self.c
        n, c = self.n, self.c
        off = k * (self.em + states * self.b)

        def f(t, y):
            e_dyn, ed = self.e_dynamic(t)
            force = self.torque(t) + c.T @ (off + k * e_dyn + d * ed)
            acc = self.Minv * (force - K @ y[:n] - C @ y[n:])
            return np.concatenate([y[n:], acc])

        def f_smooth(t, y):  # the stiffness at t itself
            e_dyn, ed = self.e_dynamic(t)
            kt = self.stiffness(t) * (states != GAP)
            force = self.torque(t) + c.T @ (kt * (self.em + states * self.b) + kt * e_dyn + d * ed)
            acc = self.Minv * (force - (self.K0 + (c.T * kt) @ c) @ y[:n] - C @ y[n:])
            return np.concatenate([y[n:], acc])
        return f_smooth if self.smooth else f


def _events(model: TrainModel, states):
    """Terminal events on the surfaces bounding each mesh's state, non-terminal on δ̇_j = 0."""
    evs, meta = [], []
    for j in range(model.m):
        if states[j] in (DRIVE, GAP):
            ev = (lambda t, y, j=j: model.delta(t, y)[0][j] - model.b[j])
            ev.terminal, ev.direction = True, (-1.0 if states[j] == DRIVE else 1.0)
            evs.append(ev)
            meta.append((j, (GAP if model.b[j] > 0 else BACK) if states[j] == DRIVE else DRIVE))
        if states[j] in (BACK, GAP):
            ev = (lambda t, y, j=j: model.delta(t, y)[0][j] + model.b[j])
            ev.terminal, ev.direction = True, (1.0 if states[j] == BACK else -1.0)
            evs.append(ev)
            meta.append((j, (GAP if model.b[j] > 0 else DRIVE) if states[j] == BACK else BACK))
    for j in range(model.m):
        ev = (lambda t, y, j=j: model.delta(t, y)[1][j])
        ev.terminal, ev.direction = False, 0.0
        evs.append(ev)
        meta.append((j, None))
    return evs, meta


def _states_of(model: TrainModel, t, y):
    d, _ = model.delta(t, y)
    return np.where(d > model.b, DRIVE, np.where(d < -model.b, BACK, GAP))


def _atol(model: TrainModel, rtol: float) -> np.ndarray:
    """Absolute tolerances: rtol times 1 % of the DTE scale, as angles (per body radius) and rates."""
    r = np.abs(model.c).max(axis=0)
    r = np.where(r > 0, r, r.max())
    angle = 0.01 * max(float((model.scale + model.b).max()), 1e-6) / r
    return rtol * np.concatenate([angle, angle * model.w.max()])


def _skipped(model: TrainModel, states, meta, sol, t_stop) -> bool:
    """An extremum of δ_j beyond a surface of mesh j's state before t_stop: a crossing skipped."""
    tol = 1e-12 * max(float((model.scale + model.b).max()), 1e-9)
    for (j, nxt), te, ye in zip(meta, sol.t_events, sol.y_events):
        if nxt is not None:
            continue
        for tt, yy in zip(te, ye):
            if tt > t_stop:
                break
            dj, s, b = model.delta(tt, yy)[0][j], states[j], model.b[j]
            if (s == DRIVE and dj < b - tol) or (s == BACK and dj > -b + tol) or (s == GAP and abs(dj) > b + tol):
                return True
    return False


def advance(model: TrainModel, y, t, t_end, states=None, t_eval=(), rtol=RTOL, max_step=None, record=None):
    """Integrate from (t, y) to t_end.  Returns (y_end, states_end, samples at t_eval).

    Region-wise DOP853 with a terminal event on every surface δ_j = ±b_j that bounds the current
    states; a piece in which an extremum lies beyond a surface is redone with an eighth of the step.

    Parameters
    ----------
    model : TrainModel
        The train's equations.
    y : array_like
        (2n,) state [q (rad), q̇ (rad/s)] at t.
    t, t_end : float
        Start and end time (s).
    states : array_like, optional
        (m,) contact states at t; default those of y.
    t_eval : array_like
        Sample times in (t, t_end] (s).
    rtol : float
        Relative tolerance of DOP853.  Default ``RTOL`` = 1e-12.
    max_step : float, optional
        Largest step (s); default 1/40 of the period of the fastest mode, mesh or harmonic.
    record : dict, optional
        A dict accumulating per mesh 'min', 'max' (δ), 'drive', 'back' (contact onsets) and
        'visited' (states).

    Returns
    -------
    y_end : numpy.ndarray
        (2n,) state at t_end.
    states_end : numpy.ndarray
        (m,) contact states at t_end.
    samples : numpy.ndarray
        (len(t_eval), 2n) states at t_eval.

    Raises
    ------
    RuntimeError
        The integration fails, or a crossing cannot be resolved.
    """
    y = np.array(y, dtype=float)
    states = _states_of(model, t, y) if states is None else np.array(states)
    base_step = max_step or 1.0 / (40.0 * _fastest_hz(model))
    atol = _atol(model, rtol)
    t_eval = np.asarray(t_eval, dtype=float)
    samples = np.full((len(t_eval), len(y)), np.nan)
    stops = model.switch_times(t, t_end) + [t_end]
    while t < t_end - 1e-14 * max(1.0, abs(t_end)):
        seg_end = next(s for s in stops if s > t + 1e-14 * max(1.0, abs(t)))
        step = base_step
        while True:
            evs, meta = _events(model, states)
            want = np.flatnonzero((t_eval > t) & (t_eval < seg_end))
            sol = solve_ivp(model.rhs(states, 0.5 * (t + seg_end)), (t, seg_end), y, method="DOP853", rtol=rtol,
                            atol=atol, max_step=step, events=evs, t_eval=np.append(t_eval[want], seg_end))
            if sol.status < 0:
                raise RuntimeError(f"reference integration failed at t = {t}: {sol.message}")
            hit = None  # the earliest surface reached: (t, mesh, new state, y)
            for (j, nxt), te, ye in zip(meta, sol.t_events, sol.y_events):
                if nxt is not None and len(te) and (hit is None or te[0] < hit[0]):
                    hit = (float(te[0]), j, nxt, np.array(ye[0]))
            t_stop = hit[0] if hit else seg_end
            if not _skipped(model, states, meta, sol, t_stop):
                break
            step /= 8.0
            if step < 1e-9 * base_step:
                raise RuntimeError(f"reference: a crossing cannot be resolved near t = {t}")
        Ysol = np.asarray(sol.y, dtype=float).reshape(len(y), -1)  # no column when an event came first
        reached = min(len(want), Ysol.shape[1])
        samples[want[:reached]] = Ysol[:, :reached].T
        if record is not None:
            for (j, nxt), te, ye in zip(meta, sol.t_events, sol.y_events):
                if nxt is None:
                    for tt, yy in zip(te, ye):
                        if tt <= t_stop:
                            _extreme(record, j, model.delta(tt, yy)[0][j])
        if hit:
            t, j, nxt, y = hit
            states = states.copy()
            states[j] = nxt
            if record is not None:
                record["drive"][j] += nxt == DRIVE
                record["back"][j] += nxt == BACK
        else:
            t, y = seg_end, Ysol[:, -1].copy()
        samples[t_eval == t] = y
        if record is not None:
            d_now = model.delta(t, y)[0]
            for j in range(model.m):
                _extreme(record, j, d_now[j])
                record["visited"][j].add(int(states[j]))
    return y, states, samples


def _extreme(record, j, value):
    record["min"][j] = min(record["min"][j], value)
    record["max"][j] = max(record["max"][j], value)


def _fastest_hz(model: TrainModel) -> float:
    K = model.K0 + (model.c.T * model.km) @ model.c
    s = np.sqrt(model.Minv)
    w2 = np.linalg.eigvalsh(K * s[:, None] * s[None, :])
    return max(float(np.sqrt(max(w2.max(), 0.0)) / (2 * math.pi)), float(model.mesh_hz.max()),
               float(model.h_w.max(initial=0.0)) / (2 * math.pi))


def static_state(model: TrainModel) -> np.ndarray:
    """Rest under the mean load (e = e_m), with each mesh in the state its δ is in (grounded
    trains: K_states q = T + Σ c_j k_j (e_m + σ_j b_j)).

    Parameters
    ----------
    model : TrainModel
        The train's equations.

    Returns
    -------
    numpy.ndarray
        (2n,) [q (rad), 0].

    Raises
    ------
    RuntimeError
        No consistent set of contact states.
    """
    states = np.full(model.m, DRIVE)
    for _ in range(3**model.m + 1):
        k = model.km * (states != GAP)
        K = model.K0 + (model.c.T * k) @ model.c
        q = np.linalg.solve(K, model.T + model.c.T @ (k * (model.em + states * model.b)))
        d = model.c @ q - model.em
        new = np.where(d > model.b, DRIVE, np.where(d < -model.b, BACK, GAP))
        if (new == states).all():
            return np.concatenate([q, np.zeros(model.n)])
        states = new
    raise RuntimeError("no consistent static state")


def run(spec: dict, *, y0=None, t0: float = 0.0, transient_periods: int, window_periods: int,
        samples_per_T0: int = 0, rtol: float = RTOL, max_step=None) -> SimpleNamespace:
    """Transient and window of a train: per mesh its regime, contact onsets and exact δ extremes.

    From y0 (default the static state) at t0 (a multiple of T0), a transient of
    ``transient_periods`` fundamental periods, then a window of ``window_periods``: per mesh its
    regime, contact onsets per mesh period on each flank, exact δ extremes; Poincaré points at
    the period ends; δ at ``samples_per_T0`` samples per T0 of the window (if > 0).

    Parameters
    ----------
    spec : dict
        The plain mapping of a train file (``Train.as_dict(expanded=True)``: planetary stages
        written out as their planets and meshes; SI units).
    y0 : array_like, optional
        (2n,) start state [q (rad), q̇ (rad/s)]; default :func:`static_state`.
    t0 : float
        Start time (s), a multiple of T0.
    transient_periods : int
        Fundamental periods of transient.
    window_periods : int
        Fundamental periods in the window.
    samples_per_T0 : int
        Samples of δ per T0 in the window (0: none).
    rtol : float
        Relative tolerance of DOP853.
    max_step : float, optional
        Largest step (s).

    Returns
    -------
    SimpleNamespace
        ``model``, ``t_end``, ``y_end``, ``poincare`` (window_periods, 2n), ``regimes`` (per
        mesh), ``impacts_drive``, ``impacts_back`` (onsets per mesh period), ``dte_min``,
        ``dte_max`` (m), ``T0`` (s), ``mesh_hz`` (Hz); with samples also ``t`` (s) and ``dte``
        (samples, meshes) in m.

    Raises
    ------
    ValueError
        Speeds not fixed by the train, or tooth numbers that disagree.
    RuntimeError
        The integration fails.
    """
    model = TrainModel(spec)
    y = static_state(model) if y0 is None else np.array(y0, dtype=float)
    t = float(t0)
    if transient_periods:
        y, states, _ = advance(model, y, t, t + transient_periods * model.T0, rtol=rtol, max_step=max_step)
        t += transient_periods * model.T0
    else:
        states = _states_of(model, t, y)
    rec = {"min": np.full(model.m, np.inf), "max": np.full(model.m, -np.inf), "drive": np.zeros(model.m, int),
           "back": np.zeros(model.m, int), "visited": [set() for _ in range(model.m)]}
    for j in range(model.m):
        rec["visited"][j].add(int(states[j]))
        _extreme(rec, j, model.delta(t, y)[0][j])
    poincare, samples, times = [], [], []
    N = samples_per_T0
    for p in range(window_periods):
        t_end = t + model.T0
        t_eval = t + model.T0 * np.arange(1, N + 1) / N if N else ()
        y, states, smp = advance(model, y, t, t_end, states, t_eval=t_eval, rtol=rtol, max_step=max_step, record=rec)
        if N:
            samples.append(smp)
            times.append(t_eval)
        t = t_end
        poincare.append(y.copy())
    regimes = []
    for v in rec["visited"]:
        regimes.append("double-sided" if BACK in v else "single-sided" if (GAP in v and DRIVE in v)
                       else "no-contact" if GAP in v else "no-impact")
    per = window_periods * model.periods
    out = SimpleNamespace(model=model, t_end=t, y_end=y, poincare=np.array(poincare), regimes=regimes,
                          impacts_drive=rec["drive"] / per, impacts_back=rec["back"] / per,
                          dte_min=rec["min"], dte_max=rec["max"], T0=model.T0, mesh_hz=model.mesh_hz)
    if N:
        out.t = np.concatenate(times)
        Y = np.vstack(samples)
        e, _ = model.e(out.t[:, None])
        out.dte = Y[:, :model.n] @ model.c.T - e
    return out


def torque_run(spec: dict, y0, knot_t_s, knots: dict, t_eval, rtol: float = RTOL) -> SimpleNamespace:
    """From y0 at knot_t_s[0] to knot_t_s[-1] with the torques of the bodies in ``knots``
    ({body: values at knot_t_s}) linear in time between the knots (the other bodies keep the
    file's torques).  Returns t_s (= t_eval), dte_m (samples × meshes) at t_eval, the exact δ
    extremes dte_min_m, dte_max_m and contact onsets drive, back per mesh, y_end.

    Parameters
    ----------
    spec : dict
        The plain mapping of a train file (``Train.as_dict(expanded=True)``: planetary stages
        written out as their planets and meshes; SI units).
    y0 : array_like
        (2n,) state at knot_t_s[0].
    knot_t_s : array_like
        (K,) increasing knot times (s).
    knots : dict
        ``{body: (K,) torques (N·m)}``.
    t_eval : array_like
        Sample times (s).
    rtol : float
        Relative tolerance of DOP853.

    Returns
    -------
    SimpleNamespace
        ``t_s`` (s), ``dte_m`` (samples, meshes) in m, ``dte_min_m``, ``dte_max_m`` (m), ``drive``,
        ``back`` (onsets per mesh), ``y_end``.
    """
    model = TrainModel(spec)
    tk = np.asarray(knot_t_s, dtype=float)
    Tk = np.tile(model.T, (len(tk), 1))
    for body, values in knots.items():
        Tk[:, model.names.index(body)] = np.asarray(values, dtype=float)
    model.ramp = (tk, Tk)
    rec = {"min": np.full(model.m, np.inf), "max": np.full(model.m, -np.inf), "drive": np.zeros(model.m, int),
           "back": np.zeros(model.m, int), "visited": [set() for _ in range(model.m)]}
    y = np.array(y0, dtype=float)
    for j in range(model.m):
        _extreme(rec, j, model.delta(tk[0], y)[0][j])
    t_eval = np.asarray(t_eval, dtype=float)
    y, _, samples = advance(model, y, float(tk[0]), float(tk[-1]), t_eval=t_eval, rtol=rtol, record=rec)
    e, _ = model.e(t_eval[:, None])
    return SimpleNamespace(t_s=t_eval, dte_m=samples[:, :model.n] @ model.c.T - e, dte_min_m=rec["min"],
                           dte_max_m=rec["max"], drive=rec["drive"], back=rec["back"], y_end=y)


def crosscheck(spec: dict, res, periods: int = 1) -> np.ndarray:
    """Per mesh: max |δ_package − δ_reference| over the DTE range, over ``periods`` fundamental
    periods of the steady window of ``res`` (a gearstudy CaseResult of the train ``spec``), the
    reference started from the window's first state (``res.angles_rad``, ``res.rates_rad_s``).

    Parameters
    ----------
    spec : dict
        The plain mapping of a train file (``Train.as_dict(expanded=True)``: planetary stages
        written out as their planets and meshes; SI units).
    res : CaseResult
        The package's result for that train.
    periods : int
        Fundamental periods compared (at most the window).

    Returns
    -------
    numpy.ndarray
        (m,) deviations over each mesh's DTE range (dimensionless).
    """
    model = TrainModel(spec)
    N = res.samples_per_section
    n = min(len(res.t_s), periods * N + 1)
    y0 = np.concatenate([res.angles_rad[0], res.rates_rad_s[0]])
    t = res.t_s[:n]
    _, _, samples = advance(model, y0, float(t[0]), float(t[-1]), t_eval=t[1:])
    e, _ = model.e(t[1:, None])
    delta = samples[:, :model.n] @ model.c.T - e
    span = res.dtes_m.max(axis=0) - res.dtes_m.min(axis=0)
    return np.max(np.abs(res.dtes_m[1:n] - delta), axis=0) / np.where(span > 0, span, 1.0)

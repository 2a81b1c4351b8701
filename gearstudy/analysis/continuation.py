"""Pseudo-arclength continuation of periodic orbits of the stroboscopic map.

A period-k orbit is a zero of F(x, p) = P^k(x; p) − x, P the stroboscopic (mesh-period)
map of the exact propagator, p one scalar parameter.  The unknowns Y = (x·s/u_ref, p/p_ref)
(s: the state scale in metres on the line of action, u_ref = max(e_r, b), p_ref the range
continued) are followed along the branch by predictor (tangent) and corrector (Newton on
F = 0 and the arclength condition), with adaptive steps, through folds and in both
directions.  F_x = M − I comes from the monodromy matrix M (saltation included); F_p is
a forward difference in p (one more map evaluation, relative step FD_REL), kept over a
corrector's Newton iterations (a chord in p).

Along a branch every point carries its Floquet multipliers (stable: all |μ| < 1) and its
exact DTE extremes.  Between points, a change of sign of a test function is located by
bisection along the step (re-corrected at each trial) to LOCATE_TOL of the step:

* ``fold``: dp/ds changes sign (a real multiplier passes +1);
* ``period-doubling``: a real multiplier passes −1 (branch switching onto the 2k branch);
* ``neimark-sacker``: a complex pair leaves or enters the unit circle;
* ``grazing``: an extremum of δ touches ±b (δ_min − b, δ_min + b or δ_max − b changes sign):
  the regime changes there and the map is not smooth; the branch goes on past it.

The loop knows nothing of gears beyond ``_Orbit``: a problem object with residual,
Jacobians, multipliers and extremes (cf. BifurcationKit's ShootingProblem, COCO's
hybrid toolbox).

References
----------
* H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue problems", in
  P. H. Rabinowitz (ed.), Applications of Bifurcation Theory, Academic Press, New York (1977),
  359-384: pseudo-arclength continuation (the arclength condition, through folds).
* E. L. Allgower, K. Georg, Numerical Continuation Methods: An Introduction, Springer (1990);
  SIAM Classics in Applied Mathematics 45 (2003): predictor-corrector continuation, the tangent
  as the kernel of the Jacobian, step-length control.
* R. Seydel, Practical Bifurcation and Stability Analysis, 3rd ed., Springer (2010): stability
  of periodic orbits by the Floquet multipliers of the monodromy matrix, test functions and
  their location by bisection, branch switching at a period doubling.
* A. B. Nordmark, "Non-periodic motion caused by grazing incidence in an impact oscillator",
  J. Sound Vib. 145(2), 279-297 (1991): grazing, where an orbit's extremum touches a contact
  surface and the map is not smooth.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from gearstudy.core.checks import check_number
from gearstudy.core.errors import InputError
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import MAX_PERIOD, SolverOptions, classify_regime, multipliers_json
from gearstudy.gearbox import model
from gearstudy.gearbox.apply import apply_param
from gearstudy.gearbox.train import Train

CONTINUATION_PARAMS = ("speed_rpm", "backlash_m", "cm", "damping_scale", "er", "T1", "T2", "km", "km_var", "em")
NEWTON_TOL = 1e-10       # corrector: |F| / u_ref and |ΔY|
NEWTON_MAX_ITER = 12
DS_START, DS_MIN, DS_MAX = 0.01, 1e-7, 0.05  # arclength steps in units of the scaled (x, p)
MAX_TURN_RAD = 0.15      # a step may turn the tangent by at most this: curvature sets the step
LOCATE_TOL = 1e-6        # bisection stops at this fraction of the step
FD_REL = 1e-6            # relative step of the central difference in p


@dataclasses.dataclass(frozen=True)
class MeshPoint:
    """One mesh's extremes, regime and contact onsets per mesh period on a branch point.

    Attributes
    ----------
    name : str
        The mesh's name (the pair's one mesh: ``"mesh"``).
    dte_min_m, dte_max_m : float
        Exact extremes of that mesh's δ over the k periods of the orbit (m).
    regime : str
        Contact regime over the orbit (:func:`gearstudy.dynamics.solver.classify_regime`):
        ``no-contact``, ``no-impact``, ``single-sided`` or ``double-sided``.
    impacts : dict
        ``{"drive": float, "back": float}``: contact onsets on the drive and the back flank per
        period of that mesh.
    """

    name: str
    dte_min_m: float
    dte_max_m: float
    regime: str
    impacts: dict


@dataclasses.dataclass
class Point:
    """One periodic orbit on a branch: its section state, stability and extremes.

    Attributes
    ----------
    param : float
        Value of the continued parameter (its SI unit).
    x : numpy.ndarray
        State on the section t = 0, shape (n,) (the model's state vector).
    stable : bool
        All Floquet multipliers inside the unit circle, max |μ| < 1.
    multipliers : numpy.ndarray
        Floquet multipliers, shape (n,) (complex dtype when a pair is complex): the eigenvalues
        of the monodromy matrix of P^k (saltation included), by decreasing modulus.
    meshes : tuple of MeshPoint
        One per mesh (the pair: one).
    dte_min_m, dte_max_m : float
        The pair's scalars (read-only): mesh 0's extremes of δ (m).
    regime : str
        Mesh 0's contact regime (read-only).
    impacts : dict
        Mesh 0's contact onsets per mesh period, ``{"drive", "back"}`` (read-only).
    """
    param: float
    x: np.ndarray
    stable: bool
    multipliers: np.ndarray
    meshes: tuple          # MeshPoint per mesh (the pair: one)

    # the pair's scalars: its single mesh (mesh 0 of a train)
    dte_min_m = property(lambda self: self.meshes[0].dte_min_m)
    dte_max_m = property(lambda self: self.meshes[0].dte_max_m)
    regime = property(lambda self: self.meshes[0].regime)
    impacts = property(lambda self: self.meshes[0].impacts)


@dataclasses.dataclass
class Branch:
    """One continued branch of period-k orbits.

    Attributes
    ----------
    id : int
        The branch's number in the study (:attr:`Bifurcation.branch` refers to it).
    period : int
        k: the orbit's period in periods of the stroboscopic map (the pair: mesh periods; a
        train: its fundamental period T0).
    points : list of Point
        In order along the branch, from one end through the seed to the other.
    """
    id: int
    period: int
    points: list


@dataclasses.dataclass
class Bifurcation:
    """A located bifurcation (or grazing) on a branch.

    A sign change of a test function between two consecutive points, located by bisection along
    the step.

    Attributes
    ----------
    type : str
        ``"fold"`` (dp/ds changes sign, or a real multiplier passes +1), ``"period-doubling"``
        (a real multiplier passes −1), ``"neimark-sacker"`` (a complex pair crosses the unit
        circle) or ``"grazing"`` (δ_min − b, δ_min + b or δ_max − b of a mesh changes sign).
    param : float
        The located value of the continued parameter (its SI unit).
    branch : int
        :attr:`Branch.id` of the branch it lies on.
    tolerance : float
        Width of the final bisection bracket in the parameter, |dp/ds|·Δs·p_ref (its SI unit);
        the located point is an end of that bracket.
    multipliers : numpy.ndarray
        Floquet multipliers at the located point, by decreasing modulus.
    point : Point
        The orbit at the located point.
    mesh : str or None
        A grazing: the mesh whose δ touches ±b; otherwise None.

    References
    ----------
    * R. Seydel, Practical Bifurcation and Stability Analysis, 3rd ed., Springer (2010): test
      functions, Floquet multipliers.
    * A. B. Nordmark, J. Sound Vib. 145(2), 279-297 (1991): grazing.
    """
    type: str
    param: float
    branch: int
    tolerance: float   # half-width of the located bracket in the parameter
    multipliers: np.ndarray
    point: Point
    mesh: str | None = None   # grazing: the mesh whose δ touches ±b


class _Orbit:
    """P^k(x; p) − x of one pair (or train) family, in scaled unknowns."""

    def __init__(self, family, param: str, k: int, p_ref: float,
                 samples_per_period: int = SolverOptions.samples_per_period):
        check_param(family, param)
        self.family, self.param, self.k, self.p_ref = family, param, k, p_ref
        self.spp = samples_per_period
        base = model.as_system(family)
        self.scale = model.state_scale_m(base)
        a = base.mesh_arrays
        self.u_ref = max(float(a["amplitude"].max()), float(a["b"].max()), 1e-6)  # e_r + Σ e_n: the error's scale
        self._cache = {}

    def member(self, p: float):
        """The pair (or train) at parameter value p."""
        return apply_param(self.family, self.param, float(p))

    def tables(self, p: float):
        key = float(p)
        if key not in self._cache:
            if len(self._cache) > 8:
                self._cache.clear()
            system = model.as_system(self.member(key))
            self._cache[key] = kernel.build_tables(system, kernel.samples_per_T0_for(system, self.spp))
        return self._cache[key]

    def x_of(self, Y):
        return Y[:-1] * self.u_ref / self.scale

    def Y_of(self, x, p):
        return np.concatenate([x * self.scale / self.u_ref, [p / self.p_ref]])

    def _map(self, x, p, jacobian):
        tab = self.tables(p)
        x_end = x.copy()
        flow = (kernel.monodromy if jacobian else kernel.propagate)(tab, x_end, 0, tab.code_at(x, 0), self.k)
        if flow.status:
            raise ArithmeticError(kernel.STATUS_MESSAGES[flow.status])
        return x_end, flow

    def residual(self, Y, jacobian=True, parameter_derivative=True):
        """G(Y) = (P^k(x) − x)·s/u_ref and, with jacobian, [G_x, G_p] (n × n+1) and M.
        G_p is a forward difference (one more map evaluation), or None if not asked for."""
        x, p = self.x_of(Y), Y[-1] * self.p_ref
        x_end, flow = self._map(x, p, jacobian)
        G = (x_end - x) * self.scale / self.u_ref
        if not jacobian:
            return G, None, None
        S = self.scale / self.u_ref
        Gx = (flow.jacobian - np.eye(len(x))) * S[:, None] / S[None, :]
        Gp = np.full(len(x), np.nan)
        if parameter_derivative:
            hp = FD_REL * max(abs(p), self.p_ref)
            plus, _ = self._map(x, p + hp, False)
            Gp = (plus - x_end) * S / hp * self.p_ref
        return G, np.column_stack([Gx, Gp]), flow.jacobian

    def describe(self, Y, M) -> Point:
        x, p = self.x_of(Y), Y[-1] * self.p_ref
        mu = np.linalg.eigvals(M)
        mu = mu[np.argsort(-np.abs(mu), kind="stable")]
        tab = self.tables(p)
        win = kernel.record_window(tab, x.copy(), 0, tab.code_at(x, 0), self.k)
        periods = self.k * tab.system.mesh_arrays["p"]
        meshes = tuple(MeshPoint(name=name, dte_min_m=float(win.dte_min_m[j]), dte_max_m=float(win.dte_max_m[j]),
                                 regime=classify_regime(win.visited[j]),
                                 impacts={"drive": float(win.onsets_drive[j] / periods[j]),
                                          "back": float(win.onsets_back[j] / periods[j])})
                       for j, name in enumerate(tab.system.train.mesh_names))
        return Point(param=float(p), x=x.copy(), stable=bool(np.max(np.abs(mu)) < 1.0), multipliers=mu,
                     meshes=meshes)

    def margins(self, point: Point):
        """Test functions of grazing, three per mesh: δ_min − b, δ_min + b, δ_max − b (zero: an
        extremum on a surface)."""
        b = self.tables(point.param).b
        return np.array([v for m, bj in zip(point.meshes, b)
                         for v in (m.dte_min_m - bj, m.dte_min_m + bj, m.dte_max_m - bj)])


def check_param(family, param: str) -> None:
    """Check that ``param`` is a continuation parameter of this pair or train.

    Parameters
    ----------
    family : GearPair or Train
        The pair or train continued.
    param : str
        A pair: one of CONTINUATION_PARAMS; a train: ``speed_rpm``, ``<mesh>.<key>`` or
        ``<body>.inertia`` (:meth:`gearstudy.gearbox.train.Train.parameter_keys`).

    Raises
    ------
    InputError
        ``param`` is none of them; the message names the allowed ones.
    """
    if isinstance(family, Train):
        if param not in family.parameter_keys():
            raise InputError(f"continuation parameter {param!r}: allowed speed_rpm, <mesh>.<key> (mesh "
                             f"{', '.join(family.mesh_names)}), <body>.inertia (body {', '.join(family.body_names)})")
    elif param not in CONTINUATION_PARAMS:
        raise InputError(f"continuation parameter {param!r}: allowed {', '.join(CONTINUATION_PARAMS)}")


def _tangent(GY, previous=None):
    _, _, Vt = np.linalg.svd(GY)
    t = Vt[-1]
    if previous is not None and t @ previous < 0:
        t = -t
    return t / np.linalg.norm(t)


def _correct(orbit: _Orbit, Y_pred, t, reach=math.inf):
    """Newton on [G(Y); t·(Y − Y_pred)] = 0, G_p kept from the first iteration (chord in p:
    each fresh G_p costs a rebuild of the tables); (Y, GY, M) with a fresh GY, or None (also
    when the corrector wanders further than `reach` from the predictor: another branch)."""
    Y = Y_pred.copy()
    Gp = None
    for _ in range(NEWTON_MAX_ITER):
        try:
            G, GY, M = orbit.residual(Y, parameter_derivative=Gp is None)
        except (ArithmeticError, ValueError):  # diverged, or a parameter out of its range
            return None
        if Gp is None:
            Gp = GY[:, -1].copy()
        GY[:, -1] = Gp
        H = np.concatenate([G, [t @ (Y - Y_pred)]])
        J = np.vstack([GY, t])
        try:
            dY = np.linalg.solve(J, -H)
        except np.linalg.LinAlgError:
            return None
        Y = Y + dY
        if not np.all(np.isfinite(Y)) or np.linalg.norm(Y - Y_pred) > reach:
            return None
        if np.max(np.abs(dY)) < NEWTON_TOL and np.max(np.abs(G)) < 1e3 * NEWTON_TOL:
            try:
                G, GY, M = orbit.residual(Y)
            except (ArithmeticError, ValueError):
                return None
            return Y, GY, M
    return None


def _unstable_count(mu):
    return int(np.sum(np.abs(mu) > 1.0))


def _events(orbit, a: Point, b: Point, ta, tb):
    """Test-function sign changes between consecutive points a, b: [(type, index)]."""
    found = []
    if ta[-1] * tb[-1] < 0:
        found.append(("fold", None))
    ua, ub = _unstable_count(a.multipliers), _unstable_count(b.multipliers)
    if ua != ub and not found:
        found.append(("stability", max(ua, ub) - 1))
    ma, mb = orbit.margins(a), orbit.margins(b)
    for i in np.flatnonzero(np.sign(ma) != np.sign(mb)):
        found.append(("grazing", int(i)))
    return found


def _test_value(orbit, kind, index, Y, GY, M, t_ref, point):
    if kind == "fold":
        return _tangent(GY, t_ref)[-1]
    if kind == "stability":
        mu = np.sort(np.abs(np.linalg.eigvals(M)))[::-1]
        return mu[index] - 1.0
    return orbit.margins(point)[index]


def _locate(orbit, kind, index, Ya, ta, ds, Yb, branch_id):
    """Bisection along the step from Ya (tangent ta) of length ds for the zero of a test function."""
    def at(s):
        res = _correct(orbit, Ya + s * ta, ta, reach=ds)
        if res is None:
            return None
        Y, GY, M = res
        pt = orbit.describe(Y, M)
        return Y, GY, M, pt, _test_value(orbit, kind, index, Y, GY, M, ta, pt)

    lo, hi = 0.0, ds
    first = at(lo)
    last = at(hi)
    if first is None or last is None:
        return None
    f_lo, f_hi = first[4], last[4]
    best = first if abs(f_lo) < abs(f_hi) else last
    while hi - lo > LOCATE_TOL * ds:
        mid = 0.5 * (lo + hi)
        m = at(mid)
        if m is None:
            break
        if np.sign(m[4]) == np.sign(f_lo):
            lo, f_lo = mid, m[4]
        else:
            hi, f_hi = mid, m[4]
        best = m
    Y, GY, M, pt, _ = best
    mu = pt.multipliers
    if kind == "stability":
        crossing = mu[int(np.argmin(np.abs(np.abs(mu) - 1.0)))]
        if abs(crossing.imag) > 1e-6 * abs(crossing):
            kind = "neimark-sacker"
        else:
            kind = "period-doubling" if crossing.real < 0 else "fold"
    tol_p = abs(ta[-1]) * (hi - lo) * orbit.p_ref + 1e-15
    mesh = pt.meshes[index // 3].name if kind == "grazing" else None
    return Bifurcation(type=kind, param=pt.param, branch=branch_id, tolerance=tol_p, multipliers=mu, point=pt,
                       mesh=mesh)


def continue_branch(orbit: _Orbit, x0, p0, p_min, p_max, branch_id=0, direction=1.0, max_points=400,
                    ds_max=DS_MAX):
    """One branch from the orbit (x0, p0) in one direction until p leaves [p_min, p_max].

    Pseudo-arclength continuation. The seed is first corrected at fixed p0 (Newton on x alone);
    then each step predicts along the unit tangent (the null vector of [G_x, G_p], by SVD, its
    sign kept from step to step), corrects by Newton on G = 0 and t·(Y − Y_pred) = 0, and adapts
    its length: halved when the corrector fails or wanders further than 2·ds from the predictor
    (another branch) or when the tangent turns by more than MAX_TURN_RAD, grown ×1.5 (up to
    ``ds_max``) when it turns by less than a quarter of that. The branch ends at the first point
    outside [p_min, p_max] (kept), after ``max_points`` points, or when the step falls below
    DS_MIN. Between consecutive points a sign change of a test function (dp/ds; the number of
    multipliers outside the unit circle; a grazing margin) is located by bisection along the
    step (:class:`Bifurcation`).

    Parameters
    ----------
    orbit : _Orbit
        The problem P^k(x; p) − x of one pair or train family in scaled unknowns (its parameter,
        period k, parameter scale p_ref and samples per period).
    x0 : array_like of float
        Seed state on the section t = 0, shape (n,), near a period-k orbit at ``p0``.
    p0 : float
        Parameter value of the seed (its SI unit).
    p_min, p_max : float
        The parameter range followed.
    branch_id : int
        Written into the bifurcations found (:attr:`Bifurcation.branch`).
    direction : float
        +1: the first step towards increasing p; −1: towards decreasing p.
    max_points : int
        Most points on the branch, the seed included.
    ds_max : float
        The largest step (scaled arclength; p alone moves ≤ ds_max·(p_max − p_min)).

    Returns
    -------
    points : list of Point
        The branch from the seed on, in order.
    bifurcations : list of Bifurcation
        Those located between its points.
    tangents : list of numpy.ndarray
        The unit tangent (scaled (x, p)) at each point.

    Raises
    ------
    ArithmeticError
        No period-k orbit near the seed (the corrector at fixed p0 fails).

    References
    ----------
    * H. B. Keller, in Applications of Bifurcation Theory, Academic Press (1977), 359-384.
    * E. L. Allgower, K. Georg, Numerical Continuation Methods: An Introduction, Springer (1990).
    """
    Y = orbit.Y_of(np.asarray(x0, float), p0)
    res = _correct(orbit, Y, np.concatenate([np.zeros(len(Y) - 1), [1.0]]))  # fix p: solve for x
    if res is None:
        raise ArithmeticError(f"no period-{orbit.k} orbit near the seed at {orbit.param} = {p0:g}")
    Y, GY, M = res
    t = _tangent(GY)
    if t[-1] * direction < 0:
        t = -t
    points, tangents, events = [orbit.describe(Y, M)], [t], []
    ds = DS_START
    while len(points) < max_points:
        step = _correct(orbit, Y + ds * t, t, reach=2 * ds)
        if step is None:
            ds *= 0.5
            if ds < DS_MIN:
                break
            continue
        Yn, GYn, Mn = step
        tn = _tangent(GYn, t)
        turn = math.acos(min(1.0, abs(float(t @ tn))))
        if turn > MAX_TURN_RAD and ds > DS_MIN:
            ds *= 0.5
            continue
        pt = orbit.describe(Yn, Mn)
        for kind, index in _events(orbit, points[-1], pt, t, tn):
            ev = _locate(orbit, kind, index, Y, t, ds, Yn, branch_id)
            if ev is not None:
                events.append(ev)
        Y, t = Yn, tn
        points.append(pt)
        tangents.append(tn)
        if not (p_min <= pt.param <= p_max):
            break
        if turn < 0.25 * MAX_TURN_RAD:
            ds = min(ds_max, ds * 1.5)
    return points, events, tangents


def switch_period_doubling(orbit: _Orbit, ev: Bifurcation):
    """Seed of the period-2k branch at a period-doubling point: (x, p) or None.

    The seed is the doubling point's state moved along the eigenvector of the multiplier nearest
    −1 (by 1e-2 and 1e-3 of u_ref), at p ± 1e-3·p_ref, corrected at fixed p as a period-2k orbit;
    the first that is truly period 2k (its P(x) differs from x by more than 1e-6·u_ref) is
    returned.

    Parameters
    ----------
    orbit : _Orbit
        The period-k problem the doubling was found on.
    ev : Bifurcation
        The period-doubling point.

    Returns
    -------
    tuple of (numpy.ndarray, float) or None
        (x, p): a state on the period-2k orbit and its parameter value; None if no trial
        converged onto one.
    """
    mu, _ = np.linalg.eig(_monodromy_at(orbit, ev.point.x, ev.point.param))
    M = _monodromy_at(orbit, ev.point.x, ev.point.param)
    w, V = np.linalg.eig(M)
    j = int(np.argmin(np.abs(w + 1.0)))
    v = np.real(V[:, j])
    v = v / np.max(np.abs(v * orbit.scale)) * orbit.u_ref
    doubled = _Orbit(orbit.family, orbit.param, 2 * orbit.k, orbit.p_ref, orbit.spp)
    for sign_p in (1.0, -1.0):
        for amp in (1e-2, 1e-3):
            p = ev.param + sign_p * 1e-3 * orbit.p_ref
            x = ev.point.x + amp * v
            Y = doubled.Y_of(x, p)
            res = _correct(doubled, Y, np.concatenate([np.zeros(len(Y) - 1), [1.0]]))
            if res is None:
                continue
            xs = doubled.x_of(res[0])
            once, _ = orbit._map(xs, p, False)
            if np.max(np.abs((once - xs) * orbit.scale)) > 1e-6 * orbit.u_ref:  # truly period 2k
                return xs, p
    return None


def _monodromy_at(orbit, x, p):
    return orbit._map(np.asarray(x, float).copy(), p, True)[1].jacobian


def _section_points(family, param, x, p, k, p_ref, samples_per_period=SolverOptions.samples_per_period):
    """The k section points x, P(x), …, P^{k−1}(x) of a period-k orbit."""
    one = _Orbit(family, param, 1, p_ref, samples_per_period)
    points = [np.asarray(x, float)]
    for _ in range(k - 1):
        try:
            points.append(one._map(points[-1].copy(), p, False)[0])
        except ArithmeticError:
            break
    return points


def _on_branch(orbit, branches, x, p, period):
    """Is the orbit through (x, p) on a branch already followed?  The branch's orbit at p is
    re-solved by Newton from its interpolated points (interpolation alone errs on curved
    branches) and compared with x."""
    fix_p = np.concatenate([np.zeros(len(x)), [1.0]])
    for br in branches:
        if br.period != period:
            continue
        for a, b in zip(br.points[:-1], br.points[1:]):
            lo, hi = sorted((a.param, b.param))
            if not (lo - 1e-9 * orbit.p_ref <= p <= hi + 1e-9 * orbit.p_ref):
                continue
            w = 0.0 if hi == lo else (p - a.param) / (b.param - a.param)
            xi = a.x + w * (b.x - a.x)
            if np.max(np.abs((xi - x) * orbit.scale)) < 1e-3 * orbit.u_ref:
                return True
            solved = _correct(orbit, orbit.Y_of(xi, p), fix_p)
            if solved is not None and np.max(np.abs((orbit.x_of(solved[0]) - x) * orbit.scale)) < 1e-6 * orbit.u_ref:
                return True
    return False


def find_branches(family, param: str, p_from: float, p_to: float, seeds=(), *,
                  max_period: int = 4, switch_branches: bool = True, max_points: int = 400,
                  samples_per_period: int = SolverOptions.samples_per_period, ds_max: float = DS_MAX):
    """Continue every seed in both directions over [p_from, p_to]: branches and bifurcations.

    Each seed (x, p, period) is continued in both directions (:func:`continue_branch`) unless one
    of its k section points lies on a branch already followed; at each period doubling the
    period-2k branch is seeded (:func:`switch_period_doubling`) and queued, up to ``max_period``.
    A period-2k branch born at a doubling turns back there (the pitchfork of P^2k): that fold is
    dropped. Branches that retrace one another are merged (:func:`merge_branches`).

    Parameters
    ----------
    family : GearPair or Train
        The pair or train continued.
    param : str
        The continued parameter (:func:`check_param`).
    p_from, p_to : float
        The range, ``p_from < p_to`` (the parameter's SI unit); p_ref = p_to − p_from.
    seeds : iterable of tuple
        ``(x, p, period)``: a state on the section t = 0, its parameter value, its period k
        (:func:`seeds_from_simulation`).
    max_period : int
        Longest period followed; longer seeds and doubled branches are dropped.
    switch_branches : bool
        Seed and follow the period-doubled branches.
    max_points : int
        Most points per direction of a branch.
    samples_per_period : int
        Sample steps per mesh period of the propagator.
    ds_max : float
        The largest step (scaled arclength).

    Returns
    -------
    branches : list of Branch
        The distinct branches followed.
    bifurcations : list of Bifurcation
        Their bifurcations, sorted by (branch, parameter).

    Raises
    ------
    InputError
        ``p_from`` not smaller than ``p_to``; ``param`` not a continuation parameter.
    """
    if not p_from < p_to:
        raise InputError(f"--from {p_from:g} must be smaller than --to {p_to:g}")
    p_ref = p_to - p_from
    branches, events = [], []
    queue = [(np.asarray(x, float), float(p), int(k)) for x, p, k in seeds]
    while queue:
        x, p, k = queue.pop(0)
        if k > max_period:
            continue
        orbit = _Orbit(family, param, k, p_ref, samples_per_period)
        if any(_on_branch(orbit, branches, xj, p, k)
               for xj in _section_points(family, param, x, p, k, p_ref, samples_per_period)):
            continue  # the same orbit, perhaps seen from another of its k section points
        bid = len(branches)
        pts, evs = [], []
        for direction in (-1.0, 1.0):
            try:
                p_pts, p_evs, _ = continue_branch(orbit, x, p, p_from, p_to, bid, direction, max_points, ds_max)
            except ArithmeticError:
                continue
            pts = (p_pts[::-1] + pts[1:]) if direction < 0 else (pts + p_pts[1:])
            evs += p_evs
        if not pts:
            continue
        branches.append(Branch(id=bid, period=k, points=pts))
        events += evs
        if switch_branches:
            for ev in evs:
                if ev.type == "period-doubling":
                    seed = switch_period_doubling(orbit, ev)
                    if seed is not None:
                        queue.append((seed[0], seed[1], 2 * k))
    # a period-2k branch born at a doubling turns back there (the pitchfork of P^2k, both
    # halves the same orbit seen from its other section point): not a fold
    births = [e for e in events if e.type == "period-doubling"]
    period = {br.id: br.period for br in branches}
    events = [e for e in events if not (e.type == "fold" and any(
        period[e.branch] == 2 * period[d.branch] and abs(e.param - d.param) <= 1e-4 * p_ref for d in births))]
    events.sort(key=lambda e: (e.branch, e.param))
    return merge_branches(branches, events)


def _same_branch(a: Branch, b: Branch, scale: float, p_range: float, tol: float = 5e-3) -> bool:
    """Does branch ``b`` retrace branch ``a``? Same period, and ≥ 90 % of b's points lie within
    ``tol`` of a's polyline in (parameter / range, every mesh's δ_min and δ_max / scale): the
    chords of a continued branch stay within ~1e-3 of the curve, distinct orbits lie far apart."""
    if a.period != b.period or len(a.points) < 2:
        return False

    def coords(p):
        return [p.param / p_range] + [v / scale for m in p.meshes for v in (m.dte_min_m, m.dte_max_m)]

    A = np.array([coords(p) for p in a.points])
    seg0, d = A[:-1], np.diff(A, axis=0)
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    hits = 0
    for q in b.points:
        y = np.array(coords(q))
        w = np.clip(np.einsum("ij,ij->i", y - seg0, d) / dd, 0.0, 1.0)
        dist = np.min(np.linalg.norm(seg0 + w[:, None] * d - y, axis=1))
        hits += dist < tol
    return hits >= 0.9 * len(b.points)


def merge_branches(branches, events):
    """Drop the branches that retrace an earlier one, and repeated events.

    A branch that retraces an earlier one (the same orbit continued from another seed: same
    period, ≥ 90 % of its points within 5e-3 of the earlier one's polyline in scaled parameter
    and δ extremes) is dropped with its events, and repeated events (same type, branch and
    parameter to 1e-9 of the range) are kept once.

    Parameters
    ----------
    branches : list of Branch
        In the order found (an earlier branch is kept over a later one).
    events : list of Bifurcation
        The bifurcations of those branches.

    Returns
    -------
    branches : list of Branch
        The branches kept.
    events : list of Bifurcation
        The events of the kept branches, each once.
    """
    if not branches:
        return [], []
    scale = max(max(abs(m.dte_max_m), abs(m.dte_min_m)) for br in branches for p in br.points
                for m in p.meshes) or 1.0
    span = max(p.param for br in branches for p in br.points) - min(p.param for br in branches for p in br.points)
    kept = []
    for br in branches:
        if not any(_same_branch(k, br, scale, span or 1.0) for k in kept):
            kept.append(br)
    ids = {br.id for br in kept}
    seen, out = set(), []
    for ev in events:
        key = (ev.type, ev.branch, round(ev.param / (1e-9 * (span or 1.0))))
        if ev.branch in ids and key not in seen:
            seen.add(key)
            out.append(ev)
    return kept, out


def seeds_from_simulation(family, param: str, values, starts=None, **solver_options):
    """Continuation seeds: periodic steady states found by simulation.

    Periodic steady states (x, p, period) found by simulate at the given parameter values,
    from the static equilibrium and from the final states of an up and a down sweep.

    At each value of an up and then a down run, :func:`gearstudy.dynamics.solver.simulate` starts
    from the previous value's final state (the first: the static equilibrium) and from each of
    ``starts``; every periodic case with status ok is a seed.

    Parameters
    ----------
    family : GearPair or Train
        The pair or train.
    param : str
        The parameter set at each value (:func:`gearstudy.gearbox.apply.apply_param`).
    values : numpy.ndarray
        The parameter values, increasing (the up run; reversed for the down run).
    starts : iterable of array_like, optional
        Further start states at t = 0 tried at every value.
    **solver_options
        :class:`~gearstudy.dynamics.solver.SolverOptions` fields passed to simulate.

    Returns
    -------
    list of tuple
        ``(x, p, period)``: the final state (on the section t = 0), the parameter value, the
        period k in mesh periods.
    """
    from gearstudy.dynamics.solver import simulate

    seeds = []
    for order in (values, values[::-1]):
        state = None
        for v in order:
            member = apply_param(family, param, float(v))
            for x0 in [state] + list(starts or []):
                res = simulate(member, x0=x0, **solver_options)
                if res.period and res.status == "ok":
                    seeds.append((np.asarray(res.final_state, float), float(v), res.period))
                if x0 is state and res.status != "failed":
                    state = res.final_state
    return seeds


def continue_study(family, param: str, p_from: float, p_to: float, *, seed_points: int = 6,
                   max_period: int = 4, ds_max: float = DS_MAX, **solver_options):
    """Periodic orbits over a parameter range: stable and unstable branches and their bifurcations.

    Seeds from brute-force up and down sweeps at `seed_points` values
    (:func:`seeds_from_simulation`), every seed continued (with the solver's samples per period),
    duplicates merged, period doublings switched (:func:`find_branches`).

    Parameters
    ----------
    family : GearPair or Train
        The pair (the paper's eq. (6)) or gear train; not changed.
    param : str
        The continued parameter. A pair: a name of CONTINUATION_PARAMS that
        :func:`gearstudy.gearbox.apply.apply_param` sets, ``speed_rpm`` (rpm), ``backlash_m`` (m;
        ``backlash`` is accepted too), ``cm`` (N·s/m) or ``damping_scale`` (–); a train:
        ``speed_rpm``, ``<mesh>.<key>`` or ``<body>.inertia``.
    p_from, p_to : float
        The range continued, ``p_from < p_to``, in the parameter's SI unit.
    seed_points : int
        Parameter values (evenly spaced over the range, ends included) of the seeding sweeps.
    max_period : int
        Longest orbit period followed (mesh periods; a train: periods T0).
    ds_max : float
        The largest continuation step (scaled arclength; p alone moves ≤ ds_max·(p_to − p_from)).
    **solver_options
        :class:`~gearstudy.dynamics.solver.SolverOptions` fields for the seeding simulations;
        ``samples_per_period`` is also the continuation's.

    Returns
    -------
    branches : list of Branch
        The distinct branches, each a list of :class:`Point` with stability and δ extremes.
    bifurcations : list of Bifurcation
        Folds, period doublings, Neimark–Sacker points and grazings, sorted by (branch, parameter).

    Raises
    ------
    InputError
        ``param`` not a continuation parameter (:func:`check_param`); ``seed_points`` not a whole
        number >= 1 or ``max_period`` not one in [1, 16]; ``p_from`` not smaller than ``p_to``; ``p_from``
        or ``p_to`` out of the parameter's range (checked before anything is simulated); an
        unknown solver option.

    References
    ----------
    * H. B. Keller, in Applications of Bifurcation Theory, Academic Press (1977), 359-384:
      pseudo-arclength continuation.
    * E. L. Allgower, K. Georg, Numerical Continuation Methods: An Introduction, Springer (1990).
    * R. Seydel, Practical Bifurcation and Stability Analysis, 3rd ed., Springer (2010):
      bifurcations from the Floquet multipliers, branch switching.
    * A. B. Nordmark, J. Sound Vib. 145(2), 279-297 (1991): grazing.
    """
    if param == "backlash" and not isinstance(family, Train):
        param = "backlash_m"
    check_param(family, param)
    check_number("seed_points", seed_points, 1, True, integer=True)
    check_number("max_period", max_period, 1, True, MAX_PERIOD, True, integer=True)
    if not p_from < p_to:
        raise InputError(f"--from {p_from:g} must be smaller than --to {p_to:g}")
    apply_param(family, param, p_from)  # validates the range early, naming the key
    apply_param(family, param, p_to)
    seeds = seeds_from_simulation(family, param, np.linspace(p_from, p_to, seed_points), **solver_options)
    spp = SolverOptions.from_mapping(solver_options).samples_per_period
    return find_branches(family, param, p_from, p_to, seeds, max_period=max_period, ds_max=ds_max,
                         samples_per_period=spp)


def to_json(param: str, branches, events, train: bool = False) -> dict:
    """The JSON object of a continuation study (``gearstudy continue --json``).

    The `gearstudy continue --json` object; for a train each point and bifurcation carries
    `meshes` (name, regime, dte_min, dte_max) instead of the pair's scalars, and a grazing names
    its mesh.

    Parameters
    ----------
    param : str
        The continued parameter: the key of the parameter value in each point and bifurcation.
    branches : list of Branch
        From :func:`continue_study`.
    events : list of Bifurcation
        From :func:`continue_study`.
    train : bool
        Per-mesh entries (``meshes``; each with ``impacts_per_period`` too) instead of mesh 0's
        scalars.

    Returns
    -------
    dict
        ``{"param", "branches": [{"id", "period", "points"}], "bifurcations"}``; a point has
        ``param``'s value, ``stable``, ``dte_min``, ``dte_max`` (m), ``regime``,
        ``impacts_per_period`` and ``multipliers`` as [re, im] pairs; a bifurcation ``type``, the
        value, ``branch``, ``tolerance``, δ extremes and ``multipliers``.
    """
    def meshes(pt):
        return [{"name": m.name, "regime": m.regime, "dte_min": m.dte_min_m, "dte_max": m.dte_max_m,
                 "impacts_per_period": m.impacts} for m in pt.meshes]

    def point(pt):
        out = {param: pt.param, "stable": pt.stable}
        if train:
            out["meshes"] = meshes(pt)
        else:
            out.update(dte_min=pt.dte_min_m, dte_max=pt.dte_max_m, regime=pt.regime, impacts_per_period=pt.impacts)
        out["multipliers"] = multipliers_json(pt.multipliers)
        return out

    def bifurcation(ev):
        out = {"type": ev.type, param: ev.param, "branch": ev.branch, "tolerance": ev.tolerance}
        if train:
            out.update(mesh=ev.mesh, meshes=meshes(ev.point))
        else:
            out.update(dte_min=ev.point.dte_min_m, dte_max=ev.point.dte_max_m)
        out["multipliers"] = multipliers_json(ev.multipliers)
        return out

    return {"param": param,
            "branches": [{"id": br.id, "period": br.period, "points": [point(p) for p in br.points]} for br in branches],
            "bifurcations": [bifurcation(ev) for ev in events]}


def _mu_abs(mu) -> float:
    mu = np.asarray(mu)
    return float(np.max(np.abs(mu))) if mu.size else math.nan


def branch_rows(branches, events, param: str, value_of=lambda p: p, mesh_columns: bool = False, **labels):
    """Tidy rows: one per branch point, one per bifurcation.

    ``value_of`` maps the continued parameter to the value tabulated (e.g. speed → Ω); ``labels``
    go into every row.  The pair's columns (δ extremes, regime, impacts) are those of mesh 0; a
    train (or with mesh_columns any system, as a train study's tables have them) adds
    ``<mesh>.…`` columns.

    Parameters
    ----------
    branches : list of Branch
        From :func:`continue_study`.
    events : list of Bifurcation
        From :func:`continue_study`.
    param : str
        The continued parameter's name (column ``param``).
    value_of : callable
        Continued parameter → tabulated value (column ``value``); also maps ``tolerance``.
    mesh_columns : bool
        Add the ``<mesh>.`` columns for a single-mesh system too.
    **labels
        Columns added to every row (e.g. ``run``, ``window``, ``backlash_m``).

    Returns
    -------
    points : list of dict
        Per branch point: the labels, ``branch``, ``period``, ``point``, ``param``, ``value``,
        ``stable``, ``dte_min_m``, ``dte_max_m``, ``regime``, ``mu_max_abs`` (max |μ|),
        ``unstable_multipliers``, ``impacts_drive``, ``impacts_back`` (per mesh period),
        ``section_state`` (list), and per mesh ``<mesh>.dte_min_m``, ``<mesh>.dte_max_m``,
        ``<mesh>.regime``, ``<mesh>.impacts_drive``, ``<mesh>.impacts_back``.
    bifurcations : list of dict
        Per bifurcation: the labels, ``branch``, ``period``, ``type``, ``param``, ``value``,
        ``tolerance`` (in the tabulated value), ``dte_min_m``, ``dte_max_m``, ``regime``,
        ``mu_max_abs``, ``mesh`` (the grazing mesh, else ""), and the ``<mesh>.`` columns.
    """
    period = {br.id: br.period for br in branches}
    points, bifs = [], []

    def per_mesh(pt):
        if len(pt.meshes) == 1 and not mesh_columns:
            return {}
        return {f"{m.name}.{key}": value for m in pt.meshes for key, value in (
            ("dte_min_m", m.dte_min_m), ("dte_max_m", m.dte_max_m), ("regime", m.regime),
            ("impacts_drive", float(m.impacts["drive"])), ("impacts_back", float(m.impacts["back"])))}

    for br in branches:
        for i, pt in enumerate(br.points):
            points.append({**labels, "branch": br.id, "period": br.period, "point": i, "param": param,
                           "value": float(value_of(pt.param)), "stable": bool(pt.stable),
                           "dte_min_m": pt.dte_min_m, "dte_max_m": pt.dte_max_m, "regime": pt.regime,
                           "mu_max_abs": _mu_abs(pt.multipliers),
                           "unstable_multipliers": int(np.sum(np.abs(pt.multipliers) > 1.0)),
                           "impacts_drive": float(pt.impacts["drive"]), "impacts_back": float(pt.impacts["back"]),
                           "section_state": [float(v) for v in pt.x], **per_mesh(pt)})
    for ev in events:
        bifs.append({**labels, "branch": ev.branch, "period": period.get(ev.branch, 0), "type": ev.type,
                     "param": param, "value": float(value_of(ev.param)),
                     "tolerance": float(abs(value_of(ev.param + ev.tolerance) - value_of(ev.param))),
                     "dte_min_m": ev.point.dte_min_m, "dte_max_m": ev.point.dte_max_m, "regime": ev.point.regime,
                     "mu_max_abs": _mu_abs(ev.multipliers), "mesh": ev.mesh or "", **per_mesh(ev.point)})
    return points, bifs

"""The independent reference integrator near grazing (an extremum of delta touching +-b).

Near grazing a crossing pair (delta dips below the surface and comes back) can fall
inside one DOP853 step; the reference then sees an extremum d(delta)/dt = 0 on the
wrong side of the surface and locates the first crossing on the dense output
(brentq between consecutive extrema, where delta is monotone).  These tests place
period-1 orbits at 1e-6 ... 1e-3 of the DTE range on either side of a grazing on the
drive flank (delta_min = +b) and on the back flank (delta_min = -b), found by Newton
shooting, and check: termination in seconds, whole impacts per period, the side of
the surface, agreement of the margin with the graze (closed form for the drive flank),
and self-consistency of rtol 1e-12 vs 1e-10 to 1e-8 of the DTE range.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearstudy.reference import pair as R

TIGHT, LOOSE = 1e-12, 1e-10


def _q(**kw):
    q = dict(R.PAPER)
    q.update(kw)
    return q


def _two_tolerances(q, x0, n=4, spp=32):
    a = R.reference_run(q, 0.0, n, spp, rtol=TIGHT, x0=x0)
    b = R.reference_run(q, 0.0, n, spp, rtol=LOOSE, atol=R.ATOL * (LOOSE / TIGHT), x0=x0)
    return a, b


def _assert_consistent(a, b):
    rng = a.dte_max_m - a.dte_min_m
    assert abs(a.dte_min_m - b.dte_min_m) < 1e-8 * rng
    assert abs(a.dte_max_m - b.dte_max_m) < 1e-8 * rng
    assert np.max(np.abs(a.dte_m - b.dte_m)) < 1e-8 * rng
    assert a.impacts_per_period == b.impacts_per_period
    assert a.regime == b.regime
    for side in ("drive", "back"):
        assert len(a.impact_times_s[side]) == len(b.impact_times_s[side])
        if len(a.impact_times_s[side]):
            # crossing instants agree to ~1e-8 of the mesh period or better
            dt = np.abs(a.impact_times_s[side] - b.impact_times_s[side])
            assert np.max(dt) < 1e-5 * a.mesh_period_s


def _assert_whole(r):
    for side in ("drive", "back"):
        v = r.impacts_per_period[side]
        assert v == round(v), r.impacts_per_period


# --------------------------------------------------------------- drive flank, 1500 rpm
DRIVE = _q()          # the paper's pair at the project's 1500 rpm (625 Hz mesh)


@pytest.fixture(scope="module")
def drive_graze():
    return R.grazing_backlash(DRIVE, "drive")


def test_drive_graze_closed_form(drive_graze):
    g = drive_graze
    # the case of the issue: b = 4.465e-6 lies ~1e-5 of the DTE range beyond the graze
    assert g.b == pytest.approx(4.46429048514e-06, rel=1e-9)
    assert g.dte_range_m == pytest.approx(6.0632e-05, rel=1e-4)
    assert g.slope == pytest.approx(-0.67814, rel=1e-4)     # d(delta_min - b)/db
    m = (4.465e-6 - g.b) * g.slope / g.dte_range_m
    assert -2e-5 < m < -5e-6


@pytest.mark.parametrize("margin", [1e-3, 1e-5, 1e-6, -1e-6, -1e-5, -1e-3])
def test_drive_flank_near_grazing(drive_graze, margin):
    """delta_min - b = margin * range: > 0 no impact, < 0 one drive impact per period."""
    g = drive_graze
    b = g.b + margin * g.dte_range_m / g.slope
    q = _q(backlash_m=b)
    o = R.reference_orbit(q, 1, g.x)
    assert np.max(np.abs(o.multipliers)) < 1.0
    a, c = _two_tolerances(q, o.x)
    _assert_consistent(a, c)
    _assert_whole(a)
    rng = a.dte_max_m - a.dte_min_m
    got = (a.dte_min_m - b) / rng
    if margin > 0:
        assert a.impacts_per_period == {"drive": 0.0, "back": 0.0}
        assert a.regime == "no-impact"
        # the no-impact orbit is harmonic: the margin is the closed form's
        assert got == pytest.approx(margin, rel=1e-6, abs=1e-9)
    else:
        assert a.impacts_per_period == {"drive": 1.0, "back": 0.0}
        assert a.regime == "single-sided"
        assert got == pytest.approx(margin, rel=0.05)
        assert a.n_redo > 0          # these crossings fall inside one step
    assert R.poincare_drift(a.poincare, 1, a.state_scale) < 1e-8


def test_drive_flank_at_the_graze_terminates(drive_graze):
    """At the graze itself (delta_min = b within the integration error) each period is a
    tangency or a tiny crossing pair, decided by rounding: the run must finish, and its
    regime and extremes must be those of the graze."""
    g = drive_graze
    q = _q(backlash_m=g.b)
    o = R.reference_orbit(q, 1, g.x)
    a = R.reference_run(q, 0.0, 4, 32, x0=o.x)
    assert a.regime in ("no-impact", "single-sided")
    assert abs(a.dte_min_m - g.b) < 1e-9 * g.dte_range_m
    assert a.dte_max_m - a.dte_min_m == pytest.approx(g.dte_range_m, rel=1e-9)


def test_issue_case_from_rest_terminates():
    """b = 4.465e-6 from the static equilibrium (the case that did not finish in 5 min)."""
    q = _q(backlash_m=4.465e-6)
    r = R.reference_run(q, 0.05, 4, 16)
    assert r.regime == "single-sided"
    assert r.n_redo > 0


def test_samples_do_not_change_counts(drive_graze):
    g = drive_graze
    b = g.b - 1e-5 * g.dte_range_m / g.slope
    q = _q(backlash_m=b)
    o = R.reference_orbit(q, 1, g.x)
    a = R.reference_run(q, 0.0, 3, 7, x0=o.x)
    c = R.reference_run(q, 0.0, 3, 64, x0=o.x)
    assert a.impacts_per_period == c.impacts_per_period == {"drive": 1.0, "back": 0.0}
    assert np.array_equal(a.impact_times_s["drive"], c.impact_times_s["drive"]) or \
        np.max(np.abs(a.impact_times_s["drive"] - c.impact_times_s["drive"])) < 1e-12
    assert a.dte_min_m == pytest.approx(c.dte_min_m, rel=0, abs=1e-12 * g.dte_range_m)


# ----------------------------------------------------------------- back flank, 600 rpm
# Single-sided period-1 orbit at 600 rpm with er = 55 um: delta_min reaches -b at
# b_g below (found with R.grazing_backlash(BACK, "back", 1, (1.8666e-5, 2.1333e-5)),
# re-derived by the slow test).  d(delta_min + b)/db = +1.236 there; the orbit is
# stable (|mu| = 0.969, a complex pair).
BACK = _q(speed_rpm=600.0, er=5.5e-5)
BACK_B = 1.8836021144500837e-05
BACK_SLOPE = 1.236086644537768
BACK_RANGE = 1.1060839904024964e-04
BACK_X = [0.00029820123548511773, -5.791453640173348e-05, 0.005632674249868488, 0.0013765231507924238]


@pytest.mark.parametrize("margin", [1e-3, 1e-5, 1e-6, -1e-6, -1e-5, -1e-3])
def test_back_flank_near_grazing(margin):
    """delta_min + b = margin * range: > 0 single-sided, < 0 one back impact per period."""
    b = BACK_B + margin * BACK_RANGE / BACK_SLOPE
    q = dict(BACK, backlash_m=b)
    o = R.reference_orbit(q, 1, BACK_X)
    assert np.max(np.abs(o.multipliers)) < 1.0
    a, c = _two_tolerances(q, o.x)
    _assert_consistent(a, c)
    _assert_whole(a)
    rng = a.dte_max_m - a.dte_min_m
    got = (a.dte_min_m + b) / rng
    assert got == pytest.approx(margin, rel=0.05, abs=2e-8)
    if margin > 0:
        assert a.impacts_per_period == {"drive": 1.0, "back": 0.0}
        assert a.regime == "single-sided"
    else:
        assert a.impacts_per_period == {"drive": 1.0, "back": 1.0}
        assert a.regime == "double-sided"
    assert R.poincare_drift(a.poincare, 1, a.state_scale) < 1e-8


def test_back_graze_rederived():
    g = R.grazing_backlash(BACK, "back", 1, (1.8666e-5, 2.1333e-5), x_guess=BACK_X)
    assert g.b == pytest.approx(BACK_B, rel=1e-9)
    assert g.dte_range_m == pytest.approx(BACK_RANGE, rel=1e-6)


# ------------------------------------------ from the package's orbit, hard time limit
# Near-grazing cases started from the package's own period-1 orbit state (its first
# window sample, t = 8 T: the same phase as t = 0).  The issue case (drive flank,
# b = 4.465184769005853e-6, delta_min ~1e-5 of the DTE range below +b) ran forever:
# after the located crossing into the dead zone the next step spanned the whole dip
# and return, the event root finder returned the root at the segment start (the
# surface just crossed), and the run crawled on by ulps per switch.  Each case runs
# in a subprocess with a hard timeout, so a regression fails instead of hanging CI.
# Drive graze: b_g, DTE range, d(delta_min - b)/db; back flank (600 rpm, er = 55 um):
# b_g, range, d(delta_min + b)/db.
PKG_DRIVE = (4.46429048514311e-06, 6.0632e-5, -0.678)
PKG_BACK = (1.8836021144500837e-05, 1.10608e-4, 1.236)
PKG_TIMEOUT_S = 30.0

_PKG_SCRIPT = r"""
import json, sys, time
import numpy as np
from gearstudy.reference import pair as reference
from gearstudy.gearbox.params import GearPair
from gearstudy.dynamics.solver import simulate
spec = json.loads(sys.argv[1])
pair = GearPair(backlash_m=spec["b"], **spec["pair"])
r = simulate(pair)
x0 = np.array([r.theta1_rad[0], r.theta2_rad[0], r.dtheta1_rad_s[0], r.dtheta2_rad_s[0]])
p = {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}
out = {"pkg": {"dte_min_m": r.dte_min_m, "dte_max_m": r.dte_max_m, "regime": r.regime,
               "period": r.period, "impacts_per_period": r.impacts_per_period,
               "t0_over_T": r.t_s[0] / reference.mesh_period_s(p)}, "ref": []}
for kw in spec["runs"]:
    t = time.perf_counter()
    a = reference.reference_run(p, 0.0, x0=x0, **kw)
    out["ref"].append({"kw": kw, "seconds": time.perf_counter() - t, "dte_min_m": a.dte_min_m,
                       "dte_max_m": a.dte_max_m, "regime": a.regime,
                       "impacts_per_period": a.impacts_per_period, "n_redo": a.n_redo,
                       "n_spurious": a.n_spurious})
print(json.dumps(out))
"""


def _pkg_case(b, pair, runs):
    import json
    import os
    import subprocess
    import sys

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ)
    env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
    spec = json.dumps({"b": b, "pair": pair, "runs": runs})
    try:
        cp = subprocess.run([sys.executable, "-c", _PKG_SCRIPT, spec], cwd=root, env=env,
                            capture_output=True, text=True, timeout=PKG_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        pytest.fail(f"b={b!r} {pair}: did not finish within {PKG_TIMEOUT_S} s (hang near grazing)")
    assert cp.returncode == 0, cp.stderr[-3000:]
    return json.loads(cp.stdout.strip().splitlines()[-1])


def _pkg_b(flank, margin):
    bg, rng, slope = PKG_DRIVE if flank == "drive" else PKG_BACK
    return bg + margin * rng / slope


PKG_CASES = [
    # (id, flank, b, runs): margin = (delta_min -+ b)/range < 0: past the graze (impacting)
    ("drive-issue", "drive", 4.465184769005853e-06,
     [{"n_window_periods": 2}, {"n_window_periods": 2, "rtol": 1e-11},
      {"n_window_periods": 3}]),
    ("drive-1e-5", "drive", _pkg_b("drive", -1e-5), [{"n_window_periods": 2}]),
    ("drive-3e-5", "drive", _pkg_b("drive", -3e-5),
     [{"n_window_periods": 2}, {"n_window_periods": 3, "rtol": 1e-11}]),
    ("back-1e-5", "back", _pkg_b("back", -1e-5), [{"n_window_periods": 2}]),
    ("back-3e-5", "back", _pkg_b("back", -3e-5),
     [{"n_window_periods": 2}, {"n_window_periods": 3, "rtol": 1e-11}]),
]


@pytest.mark.parametrize("flank,b,runs", [c[1:] for c in PKG_CASES], ids=[c[0] for c in PKG_CASES])
def test_near_grazing_from_package_orbit(flank, b, runs):
    pair = {} if flank == "drive" else {"speed_rpm": 600.0, "er": 55e-6}
    out = _pkg_case(b, pair, runs)
    pkg = out["pkg"]
    assert pkg["period"] == 1
    assert pkg["t0_over_T"] == pytest.approx(round(pkg["t0_over_T"]), abs=1e-9)
    want = {"drive": 1.0, "back": 0.0} if flank == "drive" else {"drive": 1.0, "back": 1.0}
    assert pkg["impacts_per_period"] == want
    rng = pkg["dte_max_m"] - pkg["dte_min_m"]
    surf = b if flank == "drive" else -b
    margin = (pkg["dte_min_m"] - surf) / rng
    assert -4e-5 < margin < -5e-6          # just past the graze
    for a in out["ref"]:
        assert a["seconds"] < 20.0, a
        assert abs(a["dte_min_m"] - pkg["dte_min_m"]) < 1e-8 * rng, a
        assert abs(a["dte_max_m"] - pkg["dte_max_m"]) < 1e-8 * rng, a
        assert a["impacts_per_period"] == pkg["impacts_per_period"], a
        assert a["regime"] == pkg["regime"], a
        assert a["n_redo"] > 0, a            # the dip lies inside one step

"""A chaotic case of the classic dimensionless gear pair, verified with the reference.

x'' + 2 zeta x' + f(x) = F + (e_r/b) Omega^2 sin(Omega tau), the Kahraman-Singh form
(the free-shaft pair with ct1 = ct2 = 0): zeta = 0.05, F = 0.1, e_r/b = 0.25,
Omega = 1.3 is double-sided and non-periodic (found by a scan of Omega = 0.6...1.6,
e_r/b = 0.2...0.4; 200 forcing periods of transient).  Measured LLE (per unit tau):
two trajectories 0.0839 (rtol 1e-10) and 0.0843 (rtol 1e-11) over 300 periods;
QR/Benettin 0.078 with the second exponent -0.178 (sum = -2 zeta exactly).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearstudy.reference import pair as R

CHAOS = dict(zeta=0.05, F=0.1, er_over_b=0.25, Omega=1.3)
T = 2 * math.pi / CHAOS["Omega"]


@pytest.fixture(scope="module")
def on_attractor():
    r = R.reference_sdof(None, 100 * T, 24, 8, nondim=CHAOS)
    return r


def test_chaotic_case_is_not_periodic(on_attractor):
    r = on_attractor
    assert r.regime == "double-sided"
    assert R.reference_period(r.poincare, 1e-4, r.state_scale) is None
    assert r.impacts_per_period["back"] > 0


def test_two_trajectory_lle_positive_and_stable_under_halved_tolerance(on_attractor):
    r = on_attractor
    a = R.reference_lle_two_trajectories(None, r.x_end, r.t_end, 80, nondim=CHAOS, rtol=1e-9)
    b = R.reference_lle_two_trajectories(None, r.x_end, r.t_end, 80, nondim=CHAOS, rtol=5e-10)
    assert a.lle > 0.03 and b.lle > 0.03
    assert abs(a.lle - b.lle) < 0.25 * max(a.lle, b.lle)


def test_lle_two_independent_methods_agree(on_attractor):
    r = on_attractor
    a = R.reference_lle_two_trajectories(None, r.x_end, r.t_end, 300, nondim=CHAOS, rtol=1e-10)
    b = R.reference_lle_two_trajectories(None, r.x_end, r.t_end, 300, nondim=CHAOS, rtol=5e-11)
    q = R.reference_sdof_lle(None, r.x_end, r.t_end, 300, nondim=CHAOS)
    assert 0.05 < a.lle < 0.12 and 0.05 < b.lle < 0.12
    # finite-time estimates over 300 periods scatter by ~10 % (1 sigma, from the spread
    # of the per-period logs): the bounds are ~2-3 sigma
    assert abs(a.lle - b.lle) < 0.3 * a.lle
    assert abs(q.lle_per_s - a.lle) < 0.3 * a.lle
    # the QR spectrum sums to the trace, -2 zeta
    assert q.spectrum_per_s.sum() == pytest.approx(-2 * CHAOS["zeta"], rel=1e-6)

"""The solver where it is hardest: orbits that graze a flank.

The grazing backlash comes from the independent reference (closed form on the drive flank,
root-found on the back flank: tests/test_reference_grazing.py).  Cases sit 1e-6 … 1e-3 of
the DTE range on either side of the graze.  A period-k orbit has whole impacts per period;
regime and impacts must not depend on the step size (the step only samples an exact
solution); extremes and impacts agree with the reference integrated from the same state.
"""
import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.params import GearPair
from gearstudy.reference import pair as reference

PAPER = GearPair()
DRIVE = reference.grazing_backlash({k: v for k, v in PAPER.as_dict().items() if k != "mesh_damping"})
BACK_PAIR = GearPair(speed_rpm=600.0, er=55e-6)
BACK_B = 1.8836021144500837e-05  # re-derived by the reference in tests/test_reference_grazing.py (slow)
BACK_RANGE = 1.10608e-4
OFFSETS = (-1e-3, -1e-5, -1e-6, 1e-6, 1e-5, 1e-3)  # of the DTE range; < 0: short of the graze


def _cases():
    for off in OFFSETS:
        # drive flank: δ_min − b falls with b (slope −0.68): a larger b dips below it
        yield "drive", off, PAPER.replace(backlash_m=DRIVE.b * (1.0 + 0.0) + off * DRIVE.dte_range_m / 0.678)
        # back flank: δ_min + b rises with b (slope +1.24): a smaller b dips below −b
        yield "back", off, BACK_PAIR.replace(backlash_m=BACK_B - off * BACK_RANGE / 1.236)


CASES = list(_cases())
IDS = [f"{flank}{off:+.0e}" for flank, off, _ in CASES]


@pytest.mark.parametrize("flank, offset, pair", CASES, ids=IDS)
def test_near_grazing_orbit(flank, offset, pair):
    results = [simulate(pair, samples_per_period=n) for n in (32, 64, 128, 256)]
    first = results[0]
    assert all(r.status == "ok" and r.period == 1 for r in results)
    crossed = offset > 0
    expected = {("drive", False): "no-impact", ("drive", True): "single-sided",
                ("back", False): "single-sided", ("back", True): "double-sided"}[(flank, crossed)]
    assert first.regime == expected
    for r in results:
        assert r.regime == first.regime
        assert r.impacts_per_period == first.impacts_per_period
        for count in r.impacts_per_period.values():
            assert count == round(count)
    span = first.dte_max_m - first.dte_min_m
    for r in results[1:]:
        assert abs(r.dte_min_m - first.dte_min_m) < 1e-9 * span
    # the independent integrator from the same state on the orbit
    x0 = np.array([first.theta1_rad[0], first.theta2_rad[0], first.dtheta1_rad_s[0], first.dtheta2_rad_s[0]])
    ref = reference.reference_run({k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}, 0.0, 2, x0=x0)
    assert ref.regime == first.regime
    assert ref.impacts_per_period == first.impacts_per_period
    assert abs(ref.dte_min_m - first.dte_min_m) < 1e-8 * span
    assert abs(ref.dte_max_m - first.dte_max_m) < 1e-8 * span


def test_brute_force_fallback_near_grazing_is_step_independent():
    """Without shooting the same orbit is reached by integration: same impacts at every step size."""
    pair = PAPER.replace(backlash_m=DRIVE.b + 1e-5 * DRIVE.dte_range_m / 0.678)
    results = [simulate(pair, samples_per_period=n, shooting=False) for n in (32, 64, 128, 256)]
    assert all(r.status == "ok" and r.method == "integration" and r.period == 1 for r in results)
    assert all(r.impacts_per_period == {"drive": 1.0, "back": 0.0} for r in results)

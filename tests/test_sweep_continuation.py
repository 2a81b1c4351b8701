"""The brute-force sweep continues: each point starts from the previous point's final state.

The free-shaft gear pair x'' + 2ζx' + f(x) = F + εΩ² sin Ωτ (ζ = 0.05, F = 0.1, ε = 0.1) is
softening: below the primary resonance the linear (no-impact) orbit coexists with an impacting
one.  An up sweep from Ω = 0.6 follows the linear orbit, whose amplitude is the closed form
εΩ²/√((1 − Ω²)² + (2ζΩ)²) (in units of b), until it grazes; a down sweep from Ω = 0.8 stays on
the impacting orbit across the same interval.  A sweep that restarted every point from rest
would give the same answer in both directions.
"""
import numpy as np
import pytest

from gearstudy.analysis.bifurcation import sweep
from gearstudy.gearbox.nondim import from_dimensionless

ZETA, F, EPS = 0.05, 0.1, 0.1
OMEGAS = np.array([0.6, 0.65, 0.7, 0.8])


def _linear_amplitude(om):
    return EPS * om**2 / np.sqrt((1 - om**2) ** 2 + (2 * ZETA * om) ** 2)


@pytest.fixture(scope="module")
def both():
    pair = from_dimensionless(ZETA, F, EPS, 1.0)
    rpm = [from_dimensionless(ZETA, F, EPS, float(o)).speed_rpm for o in OMEGAS]
    df = sweep(pair, "speed_rpm", rpm, "both")
    out = {}
    for d in ("up", "down"):
        s = df[df["direction"] == d].sort_values("value")
        out[d] = s["regime"].tolist(), ((s["dte_max_m"] - s["dte_min_m"]) / 2 / pair.backlash_m).to_numpy()
    return out


def test_up_sweep_follows_the_linear_orbit_until_it_grazes(both):
    regimes, amp = both["up"]
    assert regimes[:3] == ["no-impact"] * 3
    assert amp[:3] == pytest.approx(_linear_amplitude(OMEGAS[:3]), rel=1e-6)
    assert regimes[3] == "single-sided"


def test_down_sweep_stays_on_the_impacting_orbit(both):
    regimes, amp = both["down"]
    assert regimes == ["single-sided"] * 4
    assert np.all(amp[:3] > 3 * _linear_amplitude(OMEGAS[:3]))
    # where only one orbit exists the two directions agree
    assert amp[3] == pytest.approx(both["up"][1][3], rel=1e-6)

import math

import pytest

from gearstudy.gearbox.params import SPEC, GearPair, parse_override


def test_defaults_are_the_papers_values():
    p = GearPair()
    assert (p.z1, p.z2, p.I1, p.I2, p.rb1, p.rb2) == (25, 98, 0.207, 44.355, 0.1, 0.4)
    assert (p.kt1, p.kt2, p.ct1, p.ct2, p.cm, p.km) == (0.254e6, 4.027e6, 500, 500, 800, 6e6)
    assert (p.em, p.er, p.T1, p.T2, p.phi) == (2e-5, 3e-5, 100, 300, 0)
    assert p.mesh_hz == 625.0 and SPEC["speed_rpm"][3] == "assumption"


@pytest.mark.parametrize("key, value, fragment", [
    ("I1", 0.0, "'I1' = 0.0 is out of range: allowed > 0"),
    ("backlash_m", -1e-6, "'backlash_m' = -1e-06 is out of range: allowed >= 0"),
    ("cm", -1.0, "'cm' = -1.0 is out of range: allowed >= 0"),
    ("km", math.nan, "'km' must be finite"),
    ("T1", math.inf, "'T1' must be finite"),
    ("z1", 2.5, "'z1' must be a whole number"),
    ("speed_rpm", 0.0, "'speed_rpm' = 0.0 is out of range: allowed > 0"),
])
def test_bad_values_name_the_parameter_and_range(key, value, fragment):
    with pytest.raises(ValueError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        GearPair().replace(**{key: value})


def test_unknown_parameter_is_rejected_with_the_allowed_list():
    with pytest.raises(ValueError, match=r"unknown parameter 'Kx': allowed z1, z2"):
        GearPair().replace(Kx=1.0)
    with pytest.raises(ValueError, match="unknown parameter 'bogus'"):
        parse_override("bogus=3")
    with pytest.raises(ValueError, match="must be a number"):
        parse_override("km=abc")


def test_trace_is_the_sum_of_damping_rates():
    p = GearPair()
    expected = -(500 / 0.207 + 500 / 44.355 + 800 * (0.01 / 0.207 + 0.16 / 44.355))
    assert p.trace_per_s() == pytest.approx(expected, rel=1e-15)

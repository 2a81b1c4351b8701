"""Shafts and gear blanks from their dimensions (gearstudy.gearbox.solids), checked against closed forms:
the torsion of a uniform rod, its fixed–free modes, and the inertia of discs and rings."""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from gearstudy.core.errors import InputError
from gearstudy.gearbox.solids import blank_properties, shaft_properties
from gearstudy.gearbox.train_file import train_from_mapping

G, RHO = 8.0e10, 7850.0


def _rod(segments: int, diameter_mm=100.0, length_mm=2000.0, end_inertia=1e-9):
    """A uniform rod fixed at ground, cut into ``segments`` equal shafts between small discs; a soft
    mesh to a last, separate body only because a train needs a mesh (it does not touch the rod's modes)."""
    bodies = {f"n{i}": {"inertia": end_inertia} for i in range(1, segments + 1)}
    bodies["far"] = {"inertia": 1.0}
    shafts = [{"between": [f"n{i}", "ground" if i == 1 else f"n{i - 1}"], "diameter_mm": diameter_mm,
               "length_mm": length_mm / segments, "c": 0.0} for i in range(1, segments + 1)]
    shafts.append({"between": ["far", "ground"], "k": 1.0, "c": 0.0})
    mesh = {"name": "m", "driver": f"n{segments}", "driven": "far", "z_driver": 20, "z_driven": 20, "rb_driver": 0.01,
            "rb_driven": 0.01, "km": 1e-12, "cm": 0.0, "backlash_m": 0.0, "em": 0.0, "er": 0.0}
    return train_from_mapping({"bodies": bodies, "shafts": shafts, "meshes": [mesh],
                               "speed": {"body": "n1", "rpm": 100.0}})


def _rod_frequencies_hz(train, count):
    rod = [i for i, b in enumerate(train.bodies) if b.name != "far"]
    K, inertia = train.stiffness[np.ix_(rod, rod)], train.inertia[rod]
    w2 = scipy.linalg.eigh(K, np.diag(inertia), eigvals_only=True)
    return np.sqrt(w2[:count]) / (2 * math.pi)


def test_shaft_stiffness_and_inertia_are_the_torsion_of_a_hollow_cylinder():
    k, inertia = shaft_properties(0.333, 1.0, bore_m=0.1, shear_modulus_pa=G, density_kg_m3=RHO)
    J = math.pi * (0.333 ** 4 - 0.1 ** 4) / 32
    assert k == pytest.approx(G * J / 1.0, rel=1e-14)
    assert inertia == pytest.approx(RHO * J * 1.0, rel=1e-14)


def test_one_lumped_shaft_is_the_stated_fraction_of_the_rods_first_mode():
    """Fixed–free rod: exact f1 = (1/4L)·√(G/ρ). One shaft lumped half onto its free end gives
    √2/(2πL)·√(G/ρ): 2√2/π = 0.9003 of it, the lumping's stated error (docs/trains.md)."""
    exact = math.sqrt(G / RHO) / (4 * 2.0)
    f1 = _rod_frequencies_hz(_rod(1), 1)[0]
    assert f1 / exact == pytest.approx(2 * math.sqrt(2) / math.pi, rel=1e-6)


def test_a_rod_cut_into_shafts_converges_to_its_closed_form_modes():
    """The lumped chain's modes converge to the rod's (2k − 1)/(4L)·√(G/ρ), the error falling as 1/N²."""
    exact = np.array([(2 * k - 1) / (4 * 2.0) * math.sqrt(G / RHO) for k in (1, 2, 3)])
    errors = []
    for n in (8, 16, 32):
        f = _rod_frequencies_hz(_rod(n), 3)
        errors.append(abs(f[0] / exact[0] - 1))
        assert np.allclose(f, exact, rtol=3.0 / n ** 2)
    assert errors[1] / errors[0] == pytest.approx(0.25, rel=0.05)
    assert errors[2] / errors[1] == pytest.approx(0.25, rel=0.05)


def test_blank_inertia_and_mass_of_a_disc_and_a_ring():
    b, d, bore = 0.3, 0.8, 0.2
    # a tooth ring of zero height: a solid hollow disc
    inertia, mass = blank_properties(d * (1 + 1e-12), d, b, bore, RHO)
    assert inertia == pytest.approx(RHO * math.pi * b * (d ** 4 - bore ** 4) / 32, rel=1e-9)
    assert mass == pytest.approx(RHO * math.pi * b * (d ** 2 - bore ** 2) / 4, rel=1e-9)
    # the teeth from root to tip count at half density: between the root disc and the tip disc
    d_a, d_f = 0.9, 0.8
    i_teeth, m_teeth = blank_properties(d_a, d_f, b, bore, RHO)
    i_root, m_root = blank_properties(d_f * (1 + 1e-12), d_f, b, bore, RHO)
    i_tip, m_tip = blank_properties(d_a * (1 + 1e-12), d_a, b, bore, RHO)
    assert i_teeth == pytest.approx(0.5 * (i_root + i_tip), rel=1e-9)
    assert m_teeth == pytest.approx(0.5 * (m_root + m_tip), rel=1e-9)


def test_a_train_file_takes_shaft_dimensions_and_blanks_and_writes_them_back():
    spec = {"bodies": {"a": {"blank": {"tip_diameter_mm": 380.751, "root_diameter_mm": 319.627,
                                       "face_width_mm": 360, "bore_mm": 200}},
                       "b": {"inertia": 400.0}},
            "shafts": [{"between": ["a", "ground"], "diameter_mm": 333, "length_mm": 1000, "c": 10.0},
                       {"between": ["b", "ground"], "k": 1e9, "c": 0.0}],
            "meshes": [{"name": "m", "driver": "b", "driven": "a", "z_driver": 95, "z_driven": 24, "rb_driver": 0.63,
                        "rb_driven": 0.16, "km": 5e9, "cm": 1e4, "backlash_m": 1e-4, "em": 0.0, "er": 1e-6}],
            "speed": {"body": "a", "rpm": 1000.0}}
    train = train_from_mapping(spec)
    k, shaft_inertia = shaft_properties(0.333, 1.0)
    blank_inertia, _ = blank_properties(0.380751, 0.319627, 0.36, 0.2)
    assert train.stiffness[0, 0] == pytest.approx(k, rel=1e-14)
    assert train.inertia[0] == pytest.approx(blank_inertia + 0.5 * shaft_inertia, rel=1e-14)
    again = train_from_mapping(train.as_dict())
    assert np.array_equal(again.inertia, train.inertia) and np.array_equal(again.stiffness, train.stiffness)
    assert "blank" in train.as_dict()["bodies"]["a"] and "diameter_mm" in train.as_dict()["shafts"][0]


@pytest.mark.parametrize("change, message", [
    ({"k": 1e9}, r"shafts\[0\]\.k: given as well as the shaft's dimensions"),
    ({"bore_mm": 333}, r"shafts\[0\]\.bore_mm = 333 mm is out of range: allowed < diameter_mm = 333 mm"),
    ({"length_mm": 0}, r"shafts\[0\]\.length_mm = 0 is out of range: allowed > 0"),
])
def test_bad_shaft_dimensions_name_the_key(change, message):
    spec = {"bodies": {"a": {"inertia": 1.0}, "b": {"inertia": 1.0}},
            "shafts": [{"between": ["a", "ground"], "diameter_mm": 333, "length_mm": 1000, "c": 0.0, **change}],
            "meshes": [{"name": "m", "driver": "a", "driven": "b", "z_driver": 20, "z_driven": 20, "rb_driver": 0.1,
                        "rb_driven": 0.1, "km": 1e8, "cm": 0.0, "backlash_m": 0.0, "em": 0.0, "er": 0.0}],
            "speed": {"body": "a", "rpm": 100.0}}
    with pytest.raises(InputError, match=message):
        train_from_mapping(spec)

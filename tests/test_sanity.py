"""Sanity panel: natural frequencies, modal damping, static load path, geometry, notes."""
import json
import math

import numpy as np
import pytest

from gearstudy.analysis.sanity import format_panel, modes, sanity_panel
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair


def test_paper_pair_frequencies_and_warnings():
    panel = sanity_panel(GearPair())
    json.dumps(panel, allow_nan=False)  # JSON-ready
    assert panel["natural_frequencies_hz"]["contact"] == pytest.approx([52.3, 196.3], abs=0.05)
    assert panel["natural_frequencies_hz"]["no_contact"] == pytest.approx([47.96, 176.3], abs=0.05)
    geo = panel["geometry"]
    assert geo["rb1_rel_diff"] == pytest.approx(0.1 / (25 * 6.5e-3 / 2 * math.cos(math.radians(20))) - 1)
    assert 0.25 < geo["rb1_rel_diff"] < 0.35 and not geo["ok"]
    assert any("pinion base radius" in w and "+31 %" in w for w in panel["warnings"])
    assert any("across the gap" in n for n in panel["notes"])
    text = format_panel(panel)
    assert "52.3" in text and "warning: geometry" in text


def test_standard_geometry_gives_no_geometry_warning():
    cos_a = math.cos(math.radians(20))
    pair = GearPair().replace(rb1=25 * 6.5e-3 / 2 * cos_a, rb2=98 * 6.5e-3 / 2 * cos_a, mesh_damping="contact")
    panel = sanity_panel(pair)
    assert panel["geometry"]["ok"] and not any(w.startswith("geometry") for w in panel["warnings"])
    assert not any("across the gap" in n for n in panel["notes"])


def test_static_load_path_balances_the_torques():
    pair = GearPair()
    load = sanity_panel(pair)["static_load"]
    assert load["state"] == "drive contact"
    assert load["T1_to_ground_share"] + load["T1_through_mesh_share"] == pytest.approx(1.0)
    # the gear's balance: T2 = rb2 F − kt2 θ2
    assert pair.rb2 * load["mesh_force_N"] - pair.kt2 * load["theta2_rad"] == pytest.approx(pair.T2)
    assert load["T1_to_ground_share"] == pytest.approx(0.8813, abs=1e-4)
    # stiffness-only split of an increment of T1: kt1 : rb1² (k_m in series with kt2/rb2²)
    ks = 1 / (1 / pair.km + pair.rb2**2 / pair.kt2)
    assert load["T1_increment_to_ground_share"] == pytest.approx(pair.kt1 / (pair.kt1 + pair.rb1**2 * ks))
    # with the gear shaft free, the gear's torque must all come through the mesh
    load = sanity_panel(pair.replace(kt2=0.0))["static_load"]
    assert load["T1_through_mesh_share"] == pytest.approx(pair.T2 * pair.rb1 / (pair.rb2 * pair.T1))


def test_free_shafts_send_nothing_to_ground():
    panel = sanity_panel(GearPair().replace(kt1=0.0, kt2=0.0, ct1=0.0, ct2=0.0))
    assert panel["static_load"]["T1_to_ground_share"] == 0.0
    assert panel["natural_frequencies_hz"]["contact"][0] == 0.0
    me = model.effective_mass_kg(GearPair())
    (mode,) = panel["modes"]["contact"]["modes"]
    assert mode["undamped_hz"] == pytest.approx(math.sqrt(GearPair().km / me) / (2 * math.pi), rel=1e-9)
    assert mode["damping_ratio"] == pytest.approx(GearPair().cm / (2 * math.sqrt(GearPair().km * me)), rel=1e-9)
    assert any("free shafts" in n for n in panel["notes"])


def test_damping_ratios_come_from_the_damped_eigenvalues():
    pair = GearPair()
    got = modes(pair, True)["modes"]
    A, _, _ = model.region_system(pair, model.DRIVE)
    lam = np.linalg.eigvals(A)
    for m in got:
        # each mode's (ω_n, ζ) rebuilds eigenvalues of A
        wn, z = 2 * np.pi * m["undamped_hz"], m["damping_ratio"]
        roots = np.roots([1.0, 2 * z * wn, wn**2])
        for r in roots:
            assert np.min(np.abs(lam - r)) < 1e-6 * abs(r)
    assert sorted(m["damping_ratio"] for m in got)[0] < 0.05


def test_heavy_damping_is_warned():
    # the trap: small inertias with the paper's ct = 500
    panel = sanity_panel(GearPair().replace(I1=0.01, I2=0.05))
    assert any(w.startswith("damping:") for w in panel["warnings"])
    assert max(panel["damping_ratios"]["contact"]) > 0.5


def test_overdamped_modes_are_paired():
    panel = sanity_panel(GearPair().replace(ct1=5e4, ct2=5e4, cm=1e5))
    ratios = panel["damping_ratios"]["contact"]
    assert len(ratios) == 2 and min(ratios) > 1.0
    assert panel["modes"]["contact"]["rigid_body_rates_per_s"] == []


def test_no_contact_case_note_uses_the_result():
    class Res:
        regime, force_rms_N = "no-contact", 12.5

    notes = sanity_panel(GearPair(), Res())["notes"]
    assert any("12.5 N" in n for n in notes)
    assert not any("12.5 N" in n for n in sanity_panel(GearPair().replace(mesh_damping="contact"), Res())["notes"])


def test_free_shafts_with_shaft_damping_turn_steadily():
    """The mean mesh force of the simulated response equals the steady-rotation balance."""
    from gearstudy.dynamics.solver import simulate

    pair = GearPair().replace(kt1=0.0, kt2=0.0, backlash_m=1e-4)
    load = sanity_panel(pair)["static_load"]
    res = simulate(pair, window_periods=8, lyapunov=False)
    assert res.force_stats(pair)["force_mean_N"] == pytest.approx(load["mesh_force_N"], rel=1e-6)
    assert load["T1_to_ground_damping_share"] + load["T1_through_mesh_share"] == pytest.approx(1.0)
    assert np.mean(res.dtheta1_rad_s) == pytest.approx(load["rotation_rad_s"], rel=1e-6)

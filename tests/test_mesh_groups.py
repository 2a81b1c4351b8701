"""Many-mesh trains in tables and figures: grouped labels, cross-excitation by distinct mesh
frequency, the representative meshes of a case figure."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gearstudy.analysis.spectra import cross_excitation
from gearstudy.gearbox.train import group_meshes, mesh_group_label
from gearstudy.gearbox.train_file import load_train

ROOT = Path(__file__).resolve().parents[1]


def test_group_labels_merge_equal_values_in_first_seen_order():
    assert mesh_group_label(["hss"]) == "hss"
    assert mesh_group_label(["ps1.sun-p1", "ps1.sun-p2", "ps1.ring-p1"]) == "ps1.{sun-p1,sun-p2,ring-p1}"
    assert mesh_group_label(["ps1.sun-p1", "ps1.sun-p2"]) == "ps1.sun-p{1,2}"
    assert mesh_group_label(["a", "b"]) == "a, b"
    universe = ["hss", "ps1.sun-p1", "ps1.sun-p2", "ps1.ring-p1", "lss"]
    assert mesh_group_label(universe[1:4], universe) == "ps1.* (3 meshes)"  # every mesh of ps1
    assert mesh_group_label(universe, universe) == "every mesh"
    assert mesh_group_label(universe, universe, every=False) == "hss, ps1.* (3 meshes), lss"
    got = group_meshes([("hss", 1), ("ps1.sun-p1", 2), ("ps1.sun-p2", 2), ("lss", 1)])
    assert got == [("hss, lss", 1), ("ps1.* (2 meshes)", 2)]
    assert group_meshes([("a", 1), ("b", 1)]) == [("every mesh", 1)]


def test_cross_excitation_one_column_per_distinct_foreign_frequency():
    """Sinusoids of known amplitude at each mesh frequency: the ratio is the amplitude ratio, a
    mesh frequency shared with the own one is no cross term, shared foreign ones are one column."""
    freqs = np.arange(0.0, 500.0, 1.0)
    meshes = pd.DataFrame({"mesh": ["s.a", "s.b", "hss"], "mesh_hz": [100.0, 100.0, 300.0]})
    lines = {"s.a": {100.0: 2e-6, 300.0: 5e-7}, "s.b": {100.0: 1e-6, 300.0: 1e-6}, "hss": {100.0: 3e-6, 300.0: 1e-6}}
    spectrum = pd.concat([pd.DataFrame({"mesh": m, "freq_hz": freqs,
                                        "amp_m": [lines[m].get(f, 1e-12) for f in freqs]}) for m in meshes["mesh"]])
    cx = cross_excitation(spectrum, meshes)
    assert len(cx) == 3  # s.a and s.b see hss; hss sees the stage once
    row = cx[cx["mesh"] == "hss"].iloc[0]
    assert row["at_mesh"] == "s.* (2 meshes)" and row["ratio"] == pytest.approx(3.0)
    assert cx[cx["mesh"] == "s.a"].iloc[0]["ratio"] == pytest.approx(0.25)
    assert set(cx[cx["mesh"] == "s.b"]["at_mesh"]) == {"hss"}


def test_case_figure_shows_one_planet_per_sun_and_ring_of_a_many_mesh_train():
    wt = load_train(ROOT / "config/trains/wind_turbine.yaml")
    assert len(wt.meshes) == 13
    assert wt.figure_meshes() == ("hss", "ps1.sun-p1", "ps1.ring-p1", "ps2.sun-p1", "ps2.ring-p1")
    two = load_train(ROOT / "config/trains/two_stage.yaml")
    assert two.figure_meshes() == two.mesh_names  # few meshes: every one

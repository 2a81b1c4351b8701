"""Basins of attraction and the regime atlas, checked against independent integration."""
import numpy as np
import pytest

from gearstudy.analysis import basins as B, continuation as C
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.nondim import from_dimensionless
from gearstudy.gearbox.params import GearPair
from gearstudy.reference import pair as reference

# the softening free-shaft pair at a speed inside its hysteresis loop (folds ≈ 124.8, 155.9 rpm)
PAIR = from_dimensionless(0.05, 0.1, 0.1, 1.0).replace(speed_rpm=140.0)


@pytest.fixture(scope="module")
def coexisting():
    """The two stable period-1 orbits at 140 rpm, from continued branches."""
    base = PAIR.replace(speed_rpm=120.0)
    seeds = C.seeds_from_simulation(base, "speed_rpm", np.linspace(110.0, 170.0, 5))
    branches, _ = C.find_branches(base, "speed_rpm", 110.0, 170.0, seeds, switch_branches=False)
    orbits = []
    for br in branches:
        for a, b in zip(br.points[:-1], br.points[1:]):
            if (a.param - 140.0) * (b.param - 140.0) <= 0 and a.stable and b.stable:
                orbits.append(simulate(PAIR, x0=a.x))
    return orbits


def test_two_attractors_coexist(coexisting):
    assert sorted(r.regime for r in coexisting) == ["no-impact", "single-sided"]


def test_basins_cover_the_grid_and_agree_with_the_reference(coexisting):
    b = PAIR.backlash_m
    res = B.basins(PAIR, [r.final_state[None, :] for r in coexisting], np.linspace(-3 * b, 3 * b, 12),
                   np.linspace(-0.6, 0.6, 12), model.static_equilibrium(PAIR))
    assert sum(res.fractions.values()) == pytest.approx(1.0)
    assert B.OTHER not in res.fractions
    assert min(res.fractions.values()) > 0.05  # both basins are sizeable
    # three starts re-integrated by the independent integrator end on the attractor named
    u_d, u_v = B._slice_basis(PAIR)
    x_ref = model.static_equilibrium(PAIR)
    d_ref = float(x_ref @ model.contact_vector(PAIR) - PAIR.em - PAIR.er * np.sin(PAIR.phi))
    v_ref = float(x_ref @ model.rate_vector(PAIR) - PAIR.er * PAIR.omega_rad_s * np.cos(PAIR.phi))
    p = {k: v for k, v in PAIR.as_dict().items() if k != "mesh_damping"}
    rng = np.random.default_rng(3)
    for i, j in rng.integers(0, 12, size=(3, 2)):
        y = x_ref + (res.delta_m[j] - d_ref) * u_d + (res.rate_m_s[i] - v_ref) * u_v
        x4 = np.array([y[0] / PAIR.rb1, 0.0, y[1] / PAIR.rb1, 0.0])  # [y, ẏ] in the frame θ2 = 0
        ref = reference.reference_run(p, (res.periods_needed[i, j] + 40) * PAIR.mesh_period_s, 2, x0=x4)
        target = coexisting[res.label[i, j]]
        assert ref.regime == target.regime
        assert ref.dte_max_m == pytest.approx(target.dte_max_m, rel=1e-4)


def test_regime_atlas_margins_bound_the_regimes():
    pair = GearPair()
    atlas = B.regime_atlas(pair, "speed_rpm", np.linspace(100.0, 600.0, 6), "backlash_m",
                           np.array([0.0, 2e-5, 8.8e-5]))
    assert (atlas["status"] == "ok").all() and len(atlas) == 18
    tol = 1e-12
    for _, row in atlas.iterrows():
        if row["regime"] == "no-impact":
            assert row["margin_drive_m"] >= -tol
        if row["regime"] == "double-sided":
            assert row["margin_back_m"] < tol
        if row["regime"] == "no-contact":
            assert row["margin_contact_m"] <= tol and row["margin_back_m"] >= -tol
        if row["regime"] == "single-sided":
            assert row["margin_drive_m"] <= tol and row["margin_back_m"] >= -tol and row["margin_contact_m"] >= -tol
    assert set(atlas["regime"]) >= {"no-impact", "single-sided", "no-contact"}

"""Study configuration (gearstudy.config.study) and the study-level checks of issue 14: numbers written with
YAML 1.1 exponents, sections switched off, the paper's pair decided by computing, and the Lyapunov
sum against the orbit-averaged trace under contact-only mesh damping."""
import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import yaml

from gearstudy.analysis.rows import mean_trace_per_s
from gearstudy.analysis.spectra import contact_fraction
from gearstudy.config import study as cfgmod
from gearstudy.config.study import read_schema

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = read_schema(ROOT / "workflow/schemas/config.schema.yaml")


def _merged(*names):
    """config/config.yaml with --configfile(s) merged over it key by key, as Snakemake does."""
    def update(a, b):
        for k, v in b.items():
            a[k] = update(a.get(k) or {}, v) if isinstance(v, dict) and isinstance(a.get(k), dict) else v
        return a

    out = cfgmod.load_config(ROOT / "config/config.yaml")
    for name in names:
        out = update(out, cfgmod.load_config(ROOT / "config" / name))
    return cfgmod.normalize_numbers(out)


@pytest.mark.parametrize("text, value", [("kt1: 1e5", 1e5), ("kt1: 1.0e5", 1e5), ("kt1: 2.5E-6", 2.5e-6),
                                         ("kt1: -3e+2", -300.0), ("kt1: 1.0e+5", 1e5), ("kt1: 12", 12)])
def test_yaml_exponent_forms_are_numbers(text, value):
    raw = yaml.safe_load(text)
    got = cfgmod.normalize_numbers(raw)["kt1"]
    assert isinstance(got, (int, float)) and not isinstance(got, bool) and got == pytest.approx(value)


def test_exponent_strings_only_where_numbers_belong():
    raw = yaml.safe_load('title: "1e5"\nfigures: [{name: a, label: "1e5", backlash_m: 2e-5}]\nspeed_rpm: 1.5e3')
    got = cfgmod.normalize_numbers(raw)
    assert got["title"] == "1e5" and got["figures"][0]["label"] == "1e5"
    assert got["figures"][0]["backlash_m"] == 2e-5 and got["speed_rpm"] == 1500.0
    # anything else stays a string and the schema names the key
    bad = cfgmod.normalize_numbers({**_merged(), "speed_rpm": "1e5 rpm"})
    with pytest.raises(jsonschema.ValidationError, match="1e5 rpm"):
        jsonschema.validate(bad, SCHEMA)


def test_own_pair_config_is_valid_not_the_paper_and_has_sections_off():
    config = _merged("own_pair_test.yaml")
    jsonschema.validate(config, SCHEMA)
    cfgmod.check_config(config)
    assert config["params"]["kt1"] == 1e5 and config["params"]["km"] == 2e8
    study = cfgmod.paper_study(config)
    assert not study["is_paper"] and any(d.startswith("z1 = 20") for d in study["differences"])
    assert not cfgmod.claims_wanted(config)            # auto, not the paper's pair
    assert cfgmod.section(config, "speed") is None and cfgmod.speed_chunks(config) == 0
    assert list(cfgmod.sweeps(config)) == ["cm"]        # backlash_m and speed_rpm: null
    reg = cfgmod.figure_registry(config)
    assert "speed_regimes" not in reg and "bifurcation_backlash_m" not in reg and "bifurcation_cm" in reg
    assert cfgmod.output_dirs(config)["results"] == "results/own_pair"


def test_default_config_is_the_paper_and_keeps_its_sections():
    config = _merged()
    jsonschema.validate(config, SCHEMA)
    assert cfgmod.paper_study(config) == {"is_paper": True, "differences": []}
    assert cfgmod.claims_wanted(config)
    assert set(cfgmod.sweeps(config)) == {"backlash_m", "cm", "speed_rpm"}
    assert cfgmod.output_dirs(config) == {"results": "results", "report": "report/output", "logs": "logs"}
    # a changed speed is an assumption, not another pair; a changed parameter is another pair
    assert cfgmod.paper_study({**config, "speed_rpm": 900})["is_paper"]
    assert not cfgmod.paper_study({**config, "params": {"phi": 0.1}})["is_paper"]
    assert not cfgmod.paper_study({**config, "mesh_damping": "contact"})["is_paper"]
    assert not cfgmod.paper_study({**config, "figures": config["figures"][:2]})["is_paper"]


@pytest.mark.parametrize("mode, expected", [("auto", False), ("always", True), ("never", False)])
def test_claims_mode(mode, expected):
    config = _merged("own_pair_test.yaml")
    config["speed"] = _merged()["speed"]  # claims need the speed table
    config["report"] = {"claims": mode}
    assert cfgmod.claims_wanted(config) is expected


def test_literature_config_switches_off_the_paper_sections_and_maps_nondim():
    config = _merged("literature.yaml")
    jsonschema.validate(config, SCHEMA)
    cfgmod.check_config(config)
    assert all(cfgmod.section(config, k) is None for k in ("grid", "speed", "bifurcation"))
    assert cfgmod.grid_chunks(config) == 0 and not cfgmod.claims_wanted(config)
    from gearstudy.gearbox.nondim import dimensionless

    for Om in (0.5, 1.0, 2.0):
        nd = dimensionless(cfgmod.literature_pair(config, Om))
        assert nd["zeta"] == pytest.approx(0.05) and nd["load_F"] == pytest.approx(0.1)
        assert nd["er_over_b"] == pytest.approx(0.3) and nd["Omega"] == pytest.approx(Om)


def test_sweep_switched_off_validates_and_null_elsewhere_is_rejected():
    config = _merged()
    config["bifurcation"]["backlash_m"] = None
    jsonschema.validate(config, SCHEMA)
    assert "backlash_m" not in cfgmod.sweeps(config)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({**config, "figures": None}, SCHEMA)


def test_contact_fraction_interpolates_crossings():
    t = np.linspace(0.0, 1.0, 4001)[:-1]
    d = np.sin(2 * np.pi * t)                     # |sin| > 0.5 for 2/3 of the period
    assert contact_fraction(d, 0.5) == pytest.approx(2.0 / 3.0, abs=1e-6)
    assert contact_fraction(np.full(10, 2.0), 1.0) == 1.0 and contact_fraction(np.zeros(10), 1.0) == 0.0


def test_lyapunov_sum_equals_the_orbit_averaged_trace_with_contact_only_damping():
    """Issue 14: with mesh_damping: contact the trace differs between contact and gap; the spectrum sum
    equals its time average over the orbit, not GearPair.trace_per_s() (the in-contact value)."""
    from gearstudy.dynamics.solver import simulate

    config = _merged("own_pair_test.yaml")
    pair = cfgmod.base_pair(config).replace(speed_rpm=4000.0, backlash_m=30e-6)
    res = simulate(pair)
    assert res.status == "ok" and res.regime == "single-sided"
    frac = contact_fraction(res.dte_m, pair.backlash_m)
    assert 0.2 < frac < 0.8
    total = float(res.lyapunov_spectrum_per_s.sum())
    assert total == pytest.approx(mean_trace_per_s(pair, frac), rel=2e-3)
    assert abs(total / pair.trace_per_s() - 1.0) > 0.05   # the constant trace would fail the check
    # eq. (6)'s law: the trace is the same everywhere, the old value, bit for bit
    always = pair.replace(mesh_damping="always")
    assert mean_trace_per_s(always, frac) == always.trace_per_s()


# ---------------------------------------------------------------- issue 13: continuation, atlas, basins

def test_continuation_and_atlas_sections_validate_and_switch_off():
    config = _merged()
    jsonschema.validate(config, SCHEMA)
    cfgmod.check_config(config)
    assert cfgmod.continuation_runs(config) == {"fig2": 2e-5, "fig3": 3.2e-5, "fig4": 8.8e-5}
    # two windows, n_res (1 ± band) around the computed contact resonances (≈ 126 and 471 rpm)
    windows = cfgmod.continuation_windows(config)
    res = cfgmod.resonance_speeds_rpm(config)
    assert len(windows) == 2 and res[0] == pytest.approx(125.5, abs=0.5) and res[1] == pytest.approx(471.1, abs=0.5)
    assert windows[0] == pytest.approx((0.7 * res[0], 1.3 * res[0]))
    assert cfgmod.atlas_chunks(config) == 4
    reg = cfgmod.figure_registry(config)
    assert {"frequency_response_1", "frequency_response_2", "regime_atlas"} <= set(reg)
    # listed backlash values, then each section off
    listed = {**config, "continuation": {**config["continuation"], "backlash_m": [1e-5, 5e-5]}}
    jsonschema.validate(listed, SCHEMA)
    assert cfgmod.continuation_runs(listed) == {"b0": 1e-5, "b1": 5e-5}
    off = {**config, "continuation": None, "atlas": None}
    jsonschema.validate(off, SCHEMA)
    cfgmod.check_config(off)
    assert cfgmod.continuation_runs(off) == {} and cfgmod.atlas_chunks(off) == 0
    assert not {"frequency_response_1", "regime_atlas"} & set(cfgmod.figure_registry(off))


@pytest.mark.parametrize("change, key", [
    ({"continuation": {"speed_rpm": {"band": 0.0}, "backlash_m": "figures"}}, "band"),
    ({"continuation": {"speed_rpm": {"band": 0.3}, "backlash_m": "all"}}, "backlash_m"),
    ({"continuation": {"speed_rpm": {"band": 0.3}, "backlash_m": "figures", "bogus": 1}}, "bogus"),
    ({"atlas": {"speed_rpm": {"from": 60, "to": 3000, "points": 10, "spacing": "cubic"},
                "backlash_m": {"from": 0, "to": 1e-4, "points": 5}, "chunk_rows": 2}}, "cubic"),
])
def test_bad_continuation_or_atlas_config_is_rejected_by_the_schema(change, key):
    with pytest.raises(jsonschema.ValidationError, match=key):
        jsonschema.validate({**_merged(), **change}, SCHEMA)


def test_reversed_atlas_axis_and_basins_outside_the_range_are_named():
    config = _merged()
    config["atlas"] = {**config["atlas"], "speed_rpm": {"from": 3000.0, "to": 60.0, "points": 10}}
    with pytest.raises(ValueError, match="atlas.speed_rpm"):
        cfgmod.check_config(config)
    lit = _merged("literature.yaml")
    lit["literature"]["continuation"]["basins"]["Omega"] = 5.0
    with pytest.raises(ValueError, match="basins.Omega"):
        cfgmod.check_config(lit)


def test_literature_config_continues_the_classic_pair_with_basins():
    config = _merged("literature.yaml")
    assert cfgmod.section(config, "continuation") is None and cfgmod.section(config, "atlas") is None
    lc = cfgmod.literature_continuation(config)
    assert lc["Omega"]["from"] < lc["basins"]["Omega"] < lc["Omega"]["to"]
    from gearstudy.gearbox.nondim import dimensionless

    nd = dimensionless(cfgmod.literature_continuation_pair(config, 0.66))
    assert nd["er_over_b"] == pytest.approx(0.1) and nd["Omega"] == pytest.approx(0.66)
    assert {"literature_continuation", "literature_basins"} <= set(cfgmod.figure_registry(config))


def test_solver_section_has_one_source_of_bounds_and_defaults():
    """The schema's `solver` bounds are SolverOptions.BOUNDS, and config/config.yaml (merged under
    every pair study: the one place of the pair defaults) gives SolverOptions' defaults."""
    import dataclasses

    from gearstudy.dynamics.solver import SolverOptions

    props = SCHEMA["properties"]["solver"]["properties"]
    bound_words = ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum")
    for name, spec in props.items():
        assert {k: float(v) for k, v in spec.items() if k in bound_words} == \
            {k: float(v) for k, v in SolverOptions.BOUNDS[name].items()}, name
        assert "default" not in spec, f"solver.{name}: its default is config/config.yaml's"
    defaults = {f.name: f.default for f in dataclasses.fields(SolverOptions)}
    config = cfgmod.load_config(ROOT / "config/config.yaml")
    assert set(config["solver"]) == set(props)
    assert config["solver"] == {k: defaults[k] for k in props}
    for name, bounds in SolverOptions.BOUNDS.items():  # each bound is enforced by both
        if "minimum" in bounds and name in props:
            low = bounds["minimum"] - 1
            with pytest.raises(jsonschema.ValidationError):
                jsonschema.validate({**config, "solver": {**config["solver"], name: low}}, SCHEMA)
            with pytest.raises(ValueError):
                SolverOptions(**{name: low})


def test_continuation_defaults_come_from_the_config_not_the_code():
    """seed_points / max_period: config/config.yaml for the pair, the study file for the literature
    pair (required by the schema); the stages read the key and carry no default of their own."""
    import inspect

    from gearstudy.stages import pair as study

    config = _merged()
    assert {"seed_points", "max_period"} <= set(config["continuation"])
    lit = _merged("literature.yaml")
    assert {"seed_points", "max_period"} <= set(lit["literature"]["continuation"])
    bad = json.loads(json.dumps(lit))
    del bad["literature"]["continuation"]["max_period"]
    with pytest.raises(jsonschema.ValidationError, match="max_period"):
        jsonschema.validate(bad, SCHEMA)
    for fn in (study.stage_continuation, study.stage_literature_continuation):
        src = inspect.getsource(fn)
        assert 'get("max_period"' not in src and 'get("seed_points"' not in src

"""The command-line contract scripts depend on."""
import json
import subprocess
import sys

import pandas as pd
import pytest

CLI = [sys.executable, "-m", "gearstudy.cli"]
KEYS = {"regime", "dte_min", "dte_max", "dte_rms", "impacts_per_period", "mesh_hz", "transient_s",
        "status", "lle", "lle_error", "lyapunov_spectrum", "floquet_multipliers", "motion", "period"}


def run(*args):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, timeout=300)


def test_case_json_has_the_contract_fields():
    proc = run("case", "--backlash", "2e-5", "--speed-rpm", "1500", "--set", "cm=800", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert KEYS <= set(out)
    assert out["regime"] == "single-sided" and out["motion"] == "period-1" and out["status"] == "ok"
    assert set(out["impacts_per_period"]) == {"drive", "back"} and out["mesh_hz"] == 625.0
    assert len(out["lyapunov_spectrum"]) == 4 and len(out["floquet_multipliers"]) == 4


@pytest.mark.parametrize("args, fragment", [
    (["--backlash=-1e-5"], "'backlash_m' = -1e-05 is out of range: allowed >= 0 m"),
    (["--set", "I2=0"], "'I2' = 0.0 is out of range: allowed > 0"),
    (["--set", "foo=1"], "unknown parameter 'foo'"),
    (["--set", "km"], "must look like KEY=VALUE"),
    (["--set", "er=nan"], "'er' must be finite"),
])
def test_bad_input_is_one_line_on_stderr_and_a_nonzero_exit(args, fragment):
    proc = run("case", *args, "--json")
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and fragment in proc.stderr


def test_sweep_writes_a_tidy_table(tmp_path):
    out = tmp_path / "sweep.parquet"
    proc = run("sweep", "--param", "backlash", "--from", "0", "--to", "1e-4", "--points", "3",
               "--direction", "both", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    df = pd.read_parquet(out)
    assert len(df) == 6 and list(df["direction"]) == ["up"] * 3 + ["down"] * 3
    assert df["value"].tolist() == [0.0, 5e-5, 1e-4, 1e-4, 5e-5, 0.0]
    assert (df["sweep"] == "backlash_m").all() and df["poincare_dte_m"].map(len).min() > 0


# ---------------------------------------------------------------- issue 14: CLI rough edges and features

from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from gearstudy import cli
from gearstudy.gearbox import model  # noqa: E402
from gearstudy.gearbox.params import SPEC, GearPair  # noqa: E402

N = 32  # default samples per mesh period of the paper's pair at 1500 rpm


def main(capsys, *args):
    """In-process `gearstudy ARGS`: (exit status, stdout, stderr); argparse errors included."""
    try:
        rc = cli.main(list(args))
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


def one_line_error(rc, out, err, fragment, status=2):
    assert rc == status and out == "", (rc, out, err)
    assert err.count("\n") == 1 and err.startswith("gearstudy: error: ") and fragment in err, err


@pytest.fixture(scope="module")
def paper_case(tmp_path_factory):
    """One default case, with its time series and JSON (shared by the tests below)."""
    d = tmp_path_factory.mktemp("case")
    ts = d / "ts.csv"
    proc = run("case", "--json", "--timeseries", str(ts))
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout), pd.read_csv(ts)


@pytest.mark.parametrize("args, fragment", [
    (["--backlash", "-1e-5"], "'backlash_m' = -1e-05 is out of range: allowed >= 0 m"),
    (["--speed-rpm", "-1500"], "'speed_rpm' = -1500.0 is out of range: allowed > 0 rpm"),
    (["--speed-rpm", "-inf"], "'speed_rpm' must be finite"),
    (["--set", "km_var=5"], "'km_var' = 5.0 is out of range: allowed >= 0 and < 1.66667"),
    (["--set", "contact_ratio=2"], "'contact_ratio' = 2.0 is out of range: allowed > 1 and < 2"),
    (["--backlash", "abc"], "argument --backlash: invalid float value: 'abc'"),
    (["--mesh-damping", "sometimes"], "invalid choice: 'sometimes'"),
    (["--x0", "1e-4", "-2e-5", "0"], "x0 must be 4 finite numbers [θ1, θ2, θ̇1, θ̇2]"),
    (["--x0", "1e-4,x,0,0"], "--x0 must be numbers"),
    (["--set", "kt1=0", "--set", "kt2=0", "--x0", "0", "0", "0", "0"], "x0 must be 3 finite numbers [y, θ̇1, θ̇2]"),
    (["--poincare-phase", "0.3"], "--poincare-phase = 0.3 is out of range: allowed k/32 for k = 0..31"),
    (["--poincare-phase", "-0.25"], "--poincare-phase = -0.25 is out of range"),
    (["--timeseries", "ts.txt"], "--timeseries 'ts.txt': allowed suffixes .parquet, .csv"),
    (["--timeseries", "/nonexistent/ts.csv"], "directory '/nonexistent' does not exist"),
    (["--plot", "fig.jpg"], "--plot 'fig.jpg': allowed suffixes .png, .svg, .pdf"),
    (["--plot", "/nonexistent/fig.png"], "directory '/nonexistent' does not exist"),
    (["--rtol", "-1e-8"], "rtol = -1e-08 is out of range: allowed > 0"),
    (["--samples-per-period", "2"], "samples_per_period = 2 is out of range"),
    (["--window-periods", "1.5"], "argument --window-periods: 1.5 is not a whole number"),
    (["--dimensionless", "0.05,0.1,0.3"], "--dimensionless needs 4 numbers ZETA,F,EPS,OMEGA"),
    (["--dimensionless", "0.05", "-0.1", "0.3", "1"], "'load_F' = -0.1 is out of range: allowed > 0"),
    (["--dimensionless", "0.05,0.1,0.3,1", "--backlash", "1e-5"], "do not also give backlash_m"),
    (["--dimensionless", "0.05,0.1,0.3,1", "--set", "cm=10"], "do not also give cm"),
])
def test_case_bad_input_is_one_line_and_exit_2(capsys, args, fragment):
    one_line_error(*main(capsys, "case", *args, "--json"), fragment)


def test_negative_values_parse_where_they_are_allowed(capsys):
    from gearstudy.cli import _join_values

    assert _join_values(["case", "--backlash", "-1e-5", "--set", "T1=-5", "--x0", "1", "-2e-3", "0", "-.5",
                         "--json"]) == ["case", "--backlash=-1e-5", "--set", "T1=-5", "--x0=1,-2e-3,0,-.5", "--json"]
    rc, out, err = main(capsys, "nondim", "--set", "T2=-300", "--set", "phi=-1", "--json")
    assert rc == 0, err
    assert json.loads(out)["free_shafts"] is False


def test_sweep_output_errors_create_nothing(capsys, tmp_path):
    common = ["sweep", "--param", "cm", "--from", "400", "--to", "800", "--points", "2"]
    one_line_error(*main(capsys, *common, "--out", str(tmp_path / "x.txt")), "allowed suffixes .parquet, .csv")
    missing = tmp_path / "missing" / "x.csv"
    one_line_error(*main(capsys, *common, "--out", str(missing)), f"directory '{missing.parent}' does not exist")
    assert not missing.parent.exists() and list(tmp_path.iterdir()) == []
    one_line_error(*main(capsys, *common[:-1], "1", "--out", str(tmp_path / "x.csv")), "--points = 1: allowed >= 2")


def test_csv_sweep_keeps_the_poincare_lists_for_the_bifurcation_figure(capsys, tmp_path):
    from gearstudy import plots

    out = tmp_path / "sweep.csv"
    rc, _, err = main(capsys, "sweep", "--param", "backlash", "--from", "0", "--to", "1e-4", "--points", "2",
                      "--direction", "both", "--out", str(out), "--no-lyapunov")
    assert rc == 0, err
    df = pd.read_csv(out)
    lists = df["poincare_dte_m"].map(json.loads)
    assert lists.map(len).min() > 0 and all(isinstance(v, float) for v in lists[0])
    fig = plots.bifurcation(df)
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) > 0


def test_timeseries_has_one_row_per_sample_and_units_in_the_header(paper_case):
    out, ts = paper_case
    assert list(ts.columns) == ["t_s", "theta1_rad", "theta2_rad", "dtheta1_rad_s", "dtheta2_rad_s", "dte_m",
                                "dte_rate_m_s", "mesh_force_N", "contact_state"]
    assert len(ts) == out["options"]["window_periods"] * N == 64 * N
    pair = GearPair()
    dt = np.diff(ts["t_s"].to_numpy())
    assert np.allclose(dt, pair.mesh_period_s / N, rtol=1e-6)
    # the table's extremes are the exact ones (between samples); the samples lie inside them
    assert out["dte_min_m"] <= ts["dte_m"].min() < out["dte_min_m"] + 0.01 * out["dte_amp_m"]
    assert out["dte_max_m"] >= ts["dte_m"].max() > out["dte_max_m"] - 0.01 * out["dte_amp_m"]
    e, _ = model.mesh_error(pair, ts["t_s"].to_numpy())
    assert np.allclose(pair.rb1 * ts["theta1_rad"] - pair.rb2 * ts["theta2_rad"] - e, ts["dte_m"], atol=1e-14)
    states = set(ts["contact_state"])
    assert states == {"drive", "none"}  # single-sided: drive contact and free flight, never the back flank
    assert ((ts["dte_m"] > pair.backlash_m) == (ts["contact_state"] == "drive")).all()
    force = model.mesh_force_N(pair, ts["dte_m"], ts["dte_rate_m_s"], ts["t_s"])
    assert np.allclose(force, ts["mesh_force_N"], rtol=1e-6, atol=1e-6)
    assert np.sqrt(np.mean(ts["mesh_force_N"] ** 2)) == pytest.approx(out["force_rms_N"], rel=1e-6)


def test_case_json_keeps_the_old_keys_and_adds_honest_ones(paper_case):
    out, ts = paper_case
    assert KEYS <= set(out) and out["period"] == 1
    assert out["dte_rms"] == out["dte_rms_m"] and out["dte_min"] == out["dte_min_m"]
    assert out["dte_rms"] == pytest.approx(np.sqrt(np.mean(ts["dte_m"] ** 2)), rel=1e-6)
    assert out["dte_rms_osc"] == out["dte_rms_osc_m"] == pytest.approx(np.std(ts["dte_m"]), rel=1e-6)
    assert out["dte_rms_osc_m"] < out["dte_rms_m"]  # the mean is what the old RMS adds
    assert out["force_rms_osc_N"] == pytest.approx(np.std(ts["mesh_force_N"]), rel=1e-6)
    assert out["force_max_N"] == pytest.approx(np.max(np.abs(ts["mesh_force_N"])), rel=1e-6)
    assert out["force_dyn_peak_N"] == pytest.approx(np.max(np.abs(ts["mesh_force_N"] - out["force_mean_N"])),
                                                    rel=1e-6)
    assert out["I1_kg_m2"] == SPEC["I1"][0] and out["mesh_damping"] == "always"
    assert out["speed_rpm_source"] == "assumption (default)" and out["state_kind"] == "grounded"
    assert len(out["poincare_dte_m"]) == 1 and out["poincare_phase"] == 0.0
    sanity = out["sanity"]
    assert sanity["natural_frequencies_hz"]["contact"] == pytest.approx([52.3, 196.3], abs=0.05)
    assert any("across the gap" in n for n in sanity["notes"]) and not sanity["geometry"]["ok"]


def test_x0_continues_from_a_final_state(paper_case, capsys):
    out, _ = paper_case
    rc, text, err = main(capsys, "case", "--json", "--x0", *[repr(v) for v in out["final_state"]])
    assert rc == 0, err
    again = json.loads(text)
    assert again["start_state"] == out["final_state"]
    assert again["transient_s"] < out["transient_s"] and again["regime"] == out["regime"]
    assert again["dte_min_m"] == pytest.approx(out["dte_min_m"], rel=1e-6)


def test_poincare_phase_picks_samples_of_the_window(paper_case, capsys):
    out, ts = paper_case
    rc, text, err = main(capsys, "case", "--json", "--poincare-phase", "0.5")
    assert rc == 0, err
    half = json.loads(text)
    assert half["poincare_phase"] == 0.5
    assert half["poincare_dte_m"][0] == pytest.approx(ts["dte_m"].iloc[N // 2], rel=1e-9)
    assert half["poincare_dte_m"][0] != pytest.approx(out["poincare_dte_m"][0], rel=1e-3)


def test_solver_options_as_flags(capsys):
    rc, text, err = main(capsys, "case", "--json", "--samples-per-period", "64", "--no-shooting",
                         "--benettin-check", "--window-periods", "16", "--max-transient-s", "10",
                         "--lyapunov-max-s", "4")
    assert rc == 0, err
    out = json.loads(text)
    assert out["samples_per_period"] == 64 and out["method"] == "integration"
    assert out["options"]["shooting"] is False and out["options"]["benettin_check"] is True
    assert out["options"]["window_periods"] == 16 and out["motion"] == "period-1"


def test_plot_writes_the_case_figure(capsys, tmp_path):
    for suffix in ("png", "svg"):
        path = tmp_path / f"case.{suffix}"
        rc, text, err = main(capsys, "case", "--backlash", "3.2e-5", "--plot", str(path))
        assert rc == 0, err
        assert path.stat().st_size > 10_000 and f"plot: {path}" in text
    assert (tmp_path / "case.svg").read_text().count("panel-") >= 3  # the three panels (a) (b) (c)


def test_case_help_lists_every_parameter_with_unit_and_range(capsys):
    rc, text, _ = main(capsys, "case", "--help")
    assert rc == 0
    for key, (default, unit, *_rest) in SPEC.items():
        line = next(l for l in text.splitlines() if l.strip().startswith(key + " "))
        assert unit in line and ("> " in line or ">= " in line or "any finite number" in line), line
    for flag in ("--timeseries", "--plot", "--x0", "--poincare-phase", "--samples-per-period", "--rtol",
                 "--max-transient-s", "--window-periods", "--no-shooting", "--benettin-check", "--dimensionless"):
        assert flag in text


def test_text_output_shows_the_sanity_panel(capsys):
    rc, text, err = main(capsys, "case", "--backlash", "2e-5")
    assert rc == 0, err
    assert text.startswith("ok: single-sided, period-1")
    assert "natural frequencies (Hz): contact 52.3, 196.3" in text and "warning: geometry" in text
    assert "RMS 4.458e-05 m (total), 2.139e-05 m (oscillation)" in text


def test_nondim_both_ways(capsys):
    from gearstudy.gearbox.nondim import dimensionless

    rc, text, err = main(capsys, "nondim", "--json", "--set", "kt1=0", "--set", "kt2=0")
    assert rc == 0, err
    out = json.loads(text)
    ref = dimensionless(GearPair().replace(kt1=0.0, kt2=0.0))
    for key in ("zeta", "load_F", "er_over_b", "Omega", "omega_n_rad_s", "effective_mass_kg", "mean_mesh_force_N"):
        assert out[key] == pytest.approx(ref[key], rel=1e-12)
    assert out["effective_mass_kg"] == pytest.approx(19.26, abs=0.01) and out["free_shafts"] is True
    rc, text, err = main(capsys, "nondim", "--json", "--dimensionless", "0.05,0.1,0.3,1.2")
    back = json.loads(text)
    assert [back[k] for k in ("zeta", "load_F", "er_over_b", "Omega")] == pytest.approx([0.05, 0.1, 0.3, 1.2])
    assert back["parameters"]["kt1"] == 0.0 and back["parameters"]["backlash_m"] > 0
    rc, text, err = main(capsys, "nondim")
    assert rc == 0 and "zeta" in text and "note: grounded shafts" in text
    rc, text, err = main(capsys, "nondim", "--json", "--backlash", "0")
    assert rc == 0 and json.loads(text)["load_F"] is None


def test_case_from_a_published_dimensionless_case(capsys):
    rc, text, err = main(capsys, "case", "--json", "--dimensionless", "0.05,0.1,0.3,1.0", "--window-periods", "16",
                         "--lyapunov-max-s", "2")
    assert rc == 0, err
    out = json.loads(text)
    assert out["state_kind"] == "free-sdof" and out["speed_rpm_source"] == "dimensionless"
    assert out["dimensionless_input"] == {"zeta": 0.05, "load_F": 0.1, "er_over_b": 0.3, "Omega": 1.0}
    assert [out["dimensionless"][k] for k in ("zeta", "load_F", "er_over_b", "Omega")] == pytest.approx(
        [0.05, 0.1, 0.3, 1.0])
    assert len(out["lyapunov_spectrum"]) == 2 and out["status"] == "ok"


def test_numerical_failure_exits_3(capsys, monkeypatch):
    from gearstudy.dynamics import solver

    monkeypatch.setattr(solver, "simulate",
                        lambda pair, opts=None, x0=None: solver._failed_result(pair, 32, 0.1, "state diverged"))
    rc, text, err = main(capsys, "case", "--json")
    assert rc == 3 and json.loads(text)["status"] == "failed"
    assert err == "gearstudy: error: numerical failure: state diverged\n"


def test_dictionary_command(capsys, tmp_path):
    from gearstudy.config.dictionary import data_dictionary_markdown

    rc, text, _ = main(capsys, "dictionary")
    assert rc == 0 and text == data_dictionary_markdown()
    rc, text, _ = main(capsys, "dictionary", "--out", str(tmp_path / "dd.md"))
    assert rc == 0 and (tmp_path / "dd.md").read_text() == data_dictionary_markdown()


def test_continue_json_contract():
    """`gearstudy continue` on the softening free-shaft pair: branches with stable and unstable points,
    the swept parameter under its own name, located folds."""
    from gearstudy.gearbox.nondim import from_dimensionless

    pair = from_dimensionless(0.05, 0.1, 0.1, 1.0)
    sets = [f"--set={k}={getattr(pair, k)!r}" for k in ("kt1", "kt2", "ct1", "ct2", "cm", "er")]
    proc = run("continue", "--param", "speed_rpm", "--from", "110", "--to", "170", "--backlash",
               repr(pair.backlash_m), *sets, "--seeds", "4", "--max-period", "1", "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["param"] == "speed_rpm" and out["branches"]
    point = out["branches"][0]["points"][0]
    assert {"speed_rpm", "stable", "dte_min", "dte_max", "regime", "multipliers"} <= set(point)
    assert {"id", "period", "points"} <= set(out["branches"][0])
    stabilities = {p["stable"] for br in out["branches"] for p in br["points"]}
    assert stabilities == {True, False}
    folds = [b for b in out["bifurcations"] if b["type"] == "fold"]
    assert len(folds) == 2 and all({"speed_rpm", "branch"} <= set(b) for b in folds)
    # the one form of multipliers, as case --json writes them
    assert all(set(m) == {"re", "im", "abs"} and abs(abs(complex(m["re"], m["im"])) - m["abs"]) < 1e-12
               for m in point["multipliers"])


@pytest.mark.parametrize("args, fragment", [
    (["--param", "speed_rpm", "--from", "600", "--to", "100"], "--from 600 must be smaller than --to 100"),
    (["--param", "speed_rpm", "--from", "100", "--to", "600", "--backlash", "-1e-5"], "'backlash_m' = -1e-05"),
    (["--param", "speed_rpm", "--from", "0", "--to", "600"], "'speed_rpm' = 0.0 is out of range"),
    (["--param", "speed_rpm", "--from", "100", "--to", "600", "--seeds", "0"], "seed_points = 0 is out of range"),
    (["--param", "speed_rpm", "--from", "100", "--to", "600", "--max-period", "0"],
     "max_period = 0 is out of range: allowed >= 1 and <= 16"),
    (["--param", "speed_rpm", "--from", "100", "--to", "600", "--max-period", "-1"], "max_period = -1 is out of range"),
    (["--param", "speed_rpm", "--from", "100", "--to", "600", "--seeds", "2.5"], "--seeds: 2.5 is not a whole number"),
])
def test_continue_bad_input_is_one_line(args, fragment):
    proc = run("continue", *args, "--json")
    assert proc.returncode == 2 and fragment in proc.stderr and len(proc.stderr.strip().splitlines()) == 1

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

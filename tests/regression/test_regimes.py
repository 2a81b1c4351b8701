"""Regression on classified regimes: gearstudy against goldens made by the independent integrator.

tests/regression/regimes.csv is written by make_golden.py with scipy DOP853 (event-located,
region by region), not by gearstudy; a change to the kernel, the transient rule or the
classifier that moves a case to another regime fails here, naming the case.
"""
import csv
import subprocess
import sys
from pathlib import Path

import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.params import GearPair, parse_override

HERE = Path(__file__).resolve().parent
ROWS = list(csv.DictReader(open(HERE / "regimes.csv", newline="")))
DTE_RTOL = 1e-6   # DTE extremes, of the DTE range (the goldens' own accuracy is ~1e-9)
LLE_RTOL = 0.005  # largest Lyapunov exponent, relative


def pair_of(row) -> GearPair:
    values = dict(parse_override(item) for item in row["overrides"].split(";") if item)
    return GearPair(backlash_m=float(row["backlash_m"]), speed_rpm=float(row["speed_rpm"]), **values)


def mismatches(row, res) -> list[str]:
    """Every way a gearstudy result disagrees with a golden row (empty: it agrees)."""
    out = []
    for key, got in (("expected_regime", res.regime), ("expected_motion", res.motion)):
        if got != row[key]:
            out.append(f"{key}: golden {row[key]!r}, gearstudy {got!r}")
    for key, flank in (("impacts_drive", "drive"), ("impacts_back", "back")):
        if abs(float(row[key]) - res.impacts_per_period[flank]) > 1e-9:
            out.append(f"{key}: golden {row[key]}, gearstudy {res.impacts_per_period[flank]:g}")
    span = float(row["dte_max_m"]) - float(row["dte_min_m"])
    for key, got in (("dte_min_m", res.dte_min_m), ("dte_max_m", res.dte_max_m)):
        if not abs(got - float(row[key])) <= DTE_RTOL * span:
            out.append(f"{key}: golden {row[key]}, gearstudy {got:.10g} (tolerance {DTE_RTOL:g} of the DTE range)")
    lle = float(row["lle_per_s"])
    if not abs(res.lle_per_s - lle) <= LLE_RTOL * abs(lle):  # no floor from the code's own error estimate
        out.append(f"lle_per_s: golden {lle}, gearstudy {res.lle_per_s:.6g} (tolerance {LLE_RTOL:.1%})")
    return out


@pytest.fixture(scope="module")
def results():
    return {row["case_id"]: simulate(pair_of(row)) for row in ROWS}


def test_the_golden_table_covers_what_it_must():
    regimes = {r["expected_regime"] for r in ROWS}
    assert len(ROWS) >= 40 and regimes == {"no-impact", "single-sided", "double-sided", "no-contact"}
    assert {"period-1", "period-2"} <= {r["expected_motion"] for r in ROWS}
    normal = [r for r in ROWS if r["boundary"] == "False"]
    assert min(float(r["margin"]) for r in normal) >= 0.02
    assert any(r["boundary"] == "True" for r in ROWS)


@pytest.mark.parametrize("row", ROWS, ids=[r["case_id"] for r in ROWS])
def test_case_keeps_its_regime(results, row):
    problems = mismatches(row, results[row["case_id"]])
    assert not problems, f"case {row['case_id']}: " + "; ".join(problems)


def test_a_changed_golden_regime_is_caught(results):
    row = dict(ROWS[0])
    row["expected_regime"] = "double-sided" if row["expected_regime"] != "double-sided" else "no-impact"
    assert any("expected_regime" in m and row["case_id"] not in m for m in mismatches(row, results[row["case_id"]]))


def test_golden_rows_rederive_with_the_independent_integrator():
    proc = subprocess.run([sys.executable, str(HERE / "make_golden.py"), "--check", "4"],
                          capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]

"""End to end: a small gear-train study through Snakemake (config/two_stage.yaml, shrunk), its
tables per mesh, the train report, and that a rerun has nothing to do."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
REGIMES = {"no-contact", "no-impact", "single-sided", "double-sided"}


def _small_config(workdir: Path) -> Path:
    cfg = yaml.safe_load((ROOT / "config" / "two_stage.yaml").read_text(encoding="utf-8"))
    cfg["grid"].update({"backlash_m": {"from": 0.0, "to": 8.0e-5, "points": 3},
                        "cm": {"from": 0.0, "to": 3000.0, "points": 2}, "chunk_rows": 2})
    cfg["speed"].update({"points": 4, "resonance_points": 1, "chunk": 8})
    cfg["bifurcation"] = {"speed_rpm": {"from": 400.0, "to": 1500.0, "points": 4}}
    cfg["continuation"] = {"speed_rpm": {"band": 0.05, "from": 900.0}, "seed_points": 2, "max_period": 1}
    cfg["atlas"].update({"speed_rpm": {"from": 300.0, "to": 3000.0, "points": 4, "spacing": "log"},
                         "backlash_m": {"from": 0.0, "to": 8.0e-5, "points": 2}, "chunk_rows": 1})
    cfg["solver"].update({"max_transient_s": 10.0, "lyapunov_max_s": 4.0})
    # the envelope study of a train (issue 21): a few bins, one short turbulent run, a small design
    cfg["envelope"] = {"speed_ratio": 124.0, "torque_at_rated_N_m": 100.0, "bin_width_m_s": 4.0, "chunk_bins": 4}
    cfg["turbulence"] = {"duration_s": 20.0, "wind_m_s": [8.0], "seed": 3}
    cfg["tolerances"] = {"wind_m_s": 8.0, "samples": 16, "chunk": 16, "n_boot": 20,
                         "parameters": {"stage2.backlash_m": {"dist": "uniform", "low": 1.0e-5, "high": 8.0e-5},
                                        "stage1.er": {"dist": "uniform", "low": 2.0e-5, "high": 4.0e-5}},
                         "sobol": {"n_base": 4, "n_resamples": 20}}
    cfg["output"] = {"results": "results/small", "report": "report/output/small", "logs": "logs/small"}
    path = workdir / "config" / "small_train.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def train_run(tmp_path_factory):
    work = tmp_path_factory.mktemp("train_study")
    for name in ("Snakefile", "workflow", "config", "report", "profiles"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, work / name, ignore=shutil.ignore_patterns("output", "__pycache__"))
        elif src.exists():
            shutil.copy(src, work / name)
    cfg = _small_config(work)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "--configfile", str(cfg.relative_to(work))]
    run = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=900, env=env)
    assert run.returncode == 0, run.stderr[-4000:]
    again = subprocess.run(cmd + ["-n"], cwd=work, capture_output=True, text=True, timeout=300, env=env)
    return work, again


def test_train_tables_have_a_row_per_case_and_mesh(train_run):
    work, _ = train_run
    res = work / "results" / "small"
    meshes = ["stage1", "stage2"]
    for table, n_cases in (("cases", 3 * 2), ("figure_cases", 2), ("atlas", 4 * 2)):
        df = pd.read_parquet(res / f"{table}.parquet")
        assert df["case_id"].nunique() == n_cases, table
        assert (df.groupby("case_id")["mesh"].apply(list) == pd.Series([meshes] * n_cases,
                                                                          index=sorted(df["case_id"].unique()))).all()
        ok = df[df["status"] == "ok"]
        assert len(ok) and set(ok["regime"]) <= REGIMES, table
    fc = pd.read_parquet(res / "figure_cases.parquet")
    assert (fc["xcheck_dte_error"] < 1e-6).all()  # against gearstudy.reference.train
    assert json.loads((res / "provenance.json").read_text())["git_commit"]


def test_train_report_says_which_mesh_does_what(train_run):
    work, _ = train_run
    html = (work / "report" / "output" / "small" / "report.html").read_text(encoding="utf-8")
    pdf = work / "report" / "output" / "small" / "report.pdf"
    assert pdf.stat().st_size > 10_000 and pdf.read_bytes()[:5] == b"%PDF-"
    for text in ("Sanity panel of this train", "Figure cases, mesh by mesh", "stage1", "stage2",
                 "fundamental period", "Numerical verification"):
        assert text in html, text
    assert "Figure not available" not in html


def test_train_envelope_study_per_mesh(train_run):
    """Hours per year per mesh sum to 8766 h × availability; the bins, the turbulent run and the
    tolerance design have a row per mesh, in the train's order; the report has the chapter."""
    work, _ = train_run
    env = work / "results" / "small" / "envelope"
    bins = pd.read_parquet(env / "bins.parquet")
    assert (bins.groupby("bin")["mesh"].apply(list) == pd.Series([["stage1", "stage2"]] * bins["bin"].nunique(),
                                                                 index=sorted(bins["bin"].unique()))).all()
    on = bins[bins["rotor_rpm"] > 0]
    assert (on["speed_rpm"] == 124.0 * on["rotor_rpm"]).all() and set(on["regime"]) <= REGIMES
    hours = pd.read_parquet(env / "hours.parquet")
    for mesh, df in hours.groupby("mesh"):
        assert df["hours_per_year"].sum() == pytest.approx(8766.0, rel=1e-9), mesh
    tur = pd.read_parquet(env / "turbulence.parquet")
    assert list(tur["mesh"]) == ["stage1", "stage2"] and (tur["status"] == "ok").all()
    samples = pd.read_parquet(env / "tolerances" / "samples.parquet")
    assert {"stage2.backlash_m", "stage1.er", "stage1:regime", "stage2:regime"} <= set(samples.columns)
    thr = pd.read_parquet(env / "tolerances" / "threshold.parquet")
    assert list(thr["mesh"]) == ["stage2"]  # b* only where the mesh's own backlash is toleranced
    html = (work / "report" / "output" / "small" / "report.html").read_text(encoding="utf-8")
    for text in ("Operating envelope and tolerances", "speed of pinion1", "stage2 backlash b: uniform"):
        assert text in html, text


def test_a_rerun_of_the_train_study_has_nothing_to_do(train_run):
    _, again = train_run
    assert again.returncode == 0
    assert "Nothing to be done" in again.stdout + again.stderr

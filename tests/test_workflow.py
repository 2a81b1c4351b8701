"""End to end: the Snakemake workflow on the small config, reruns, and bad configs."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearstudy.config import axis, speed_axis

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
REGIMES = {"no-contact", "no-impact", "single-sided", "double-sided"}


def _copy_workflow(dest: Path) -> Path:
    for name in ("Snakefile", "workflow", "config", "report"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("output", "__pycache__"))
        else:
            shutil.copy(src, dest / name)
    return dest


def _run(workdir: Path, *args, timeout=600):
    # the rules call the `gearstudy` entry point of the interpreter running the tests
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    return subprocess.run(SNAKEMAKE + ["--cores", "2", *args], cwd=workdir, capture_output=True,
                          text=True, timeout=timeout, env=env)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    workdir = _copy_workflow(tmp_path_factory.mktemp("study"))
    proc = _run(workdir, "--configfile", "config/test.yaml")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return workdir, proc


def test_every_declared_output_exists_and_is_sane(study):
    workdir, proc = study
    res = workdir / "results"
    # the config as the run saw it (Snakemake merges --configfile over config/config.yaml)
    config = yaml.safe_load((res / "config.resolved.yaml").read_text())
    cases = pd.read_parquet(res / "cases.parquet")
    g = config["grid"]
    assert len(cases) == g["backlash_m"]["points"] * g["damping"]["points"]
    assert pd.read_csv(res / "cases.csv").shape[0] == len(cases)
    assert set(cases["regime"]) <= REGIMES and (cases["status"] == "ok").all()
    numeric = cases[["dte_min_m", "dte_max_m", "dte_rms_m", "force_rms_N", "lle_per_s", "lle_error_per_s"]]
    assert np.isfinite(numeric.to_numpy()).all()
    speed = pd.read_parquet(res / "speed.parquet")
    assert len(speed) == len(speed_axis(config, config["speed"])) * len(config["figures"])
    figs = pd.read_parquet(res / "figure_cases.parquet")
    assert list(figs["case_id"]) == ["fig2", "fig3", "fig4"]
    for name in config["bifurcation"]:
        sweep = pd.read_parquet(res / "bifurcation" / f"{name}.parquet")
        spec = config["bifurcation"][name]
        assert len(sweep) == 2 * len(speed_axis(config, spec) if name == "speed_rpm" else axis(spec))
        assert set(sweep["direction"]) == {"up", "down"}
        assert all(len(v) > 0 for v in sweep["poincare_dte_m"])
    for svg in (res / "figures").glob("*.svg"):
        assert svg.stat().st_size > 5000, svg
    claims = json.loads((res / "claims.json").read_text())
    assert len(claims) >= 5 and all(c["holds"] in ("yes", "no", "partly", "n/a") for c in claims)
    html, pdf = workdir / "report/output/report.html", workdir / "report/output/report.pdf"
    assert html.stat().st_size > 50_000 and pdf.read_bytes().startswith(b"%PDF")
    assert str(html.relative_to(workdir)) in proc.stdout + proc.stderr  # the last rule prints the paths
    for log in (workdir / "logs").glob("simulate_grid_*.log"):
        assert "cases done" in log.read_text()


def test_rerun_does_nothing_and_tables_are_deterministic(study):
    workdir, _ = study
    proc = _run(workdir, "--configfile", "config/test.yaml")
    assert proc.returncode == 0 and "Nothing to be done" in proc.stdout + proc.stderr
    before = (workdir / "results/cases.parquet").read_bytes()
    speed_before = (workdir / "results/speed.csv").read_bytes()
    proc = _run(workdir, "--configfile", "config/test.yaml", "--forcerun", "simulate_grid", "speed_sweep",
                "--until", "tables")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (workdir / "results/cases.parquet").read_bytes() == before
    assert (workdir / "results/speed.csv").read_bytes() == speed_before


def test_one_config_change_reruns_only_what_depends_on_it(study):
    workdir, _ = study
    config = yaml.safe_load((workdir / "config/test.yaml").read_text())
    config["nolds"]["max_samples"] = 1400
    (workdir / "config/changed.yaml").write_text(yaml.safe_dump(config))
    proc = _run(workdir, "--configfile", "config/changed.yaml", "-n")
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = proc.stdout
    assert "figure_case" in out and "simulate_grid" not in out and "speed_sweep" not in out
    assert "bifurcation " not in out.replace("bifurcation_", "")


BAD = {
    "wrong type": ({"speed_rpm": "fast"}, "speed_rpm"),
    "out of range": ({"grid": {"damping_axis": "cm", "backlash_m": {"from": 0.0, "to": 1e-4, "points": 1},
                               "damping": {"from": 400.0, "to": 1200.0, "points": 3}, "chunk_rows": 2}},
                     "points"),
    "unknown key": ({"bogus_key": 1}, "bogus_key"),
    "non-physical parameter": ({"params": {"I1": -0.2}}, "I1"),
    "reversed axis": ({"speed": {"from": 3000.0, "to": 100.0, "points": 4, "chunk": 2}}, "speed"),
}


@pytest.mark.parametrize("kind", BAD)
def test_bad_config_fails_before_any_job_names_the_key(tmp_path, kind):
    change, key = BAD[kind]
    workdir = _copy_workflow(tmp_path)
    config = yaml.safe_load((workdir / "config/test.yaml").read_text())
    config.update(change)
    (workdir / "config/bad.yaml").write_text(yaml.safe_dump(config))
    proc = _run(workdir, "--configfile", "config/bad.yaml", timeout=120)
    assert proc.returncode != 0
    assert key in proc.stderr + proc.stdout
    assert not (workdir / "results").exists() and not (workdir / "logs").exists()

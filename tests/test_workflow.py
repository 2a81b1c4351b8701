"""End to end: the Snakemake workflow on the small config, reruns, and bad configs."""
import json
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearstudy.config.study import axis, speed_axis

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
REGIMES = {"no-contact", "no-impact", "single-sided", "double-sided"}


def _copy_workflow(dest: Path) -> Path:
    for name in ("Snakefile", "workflow", "profiles", "config", "report"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("output", "__pycache__"))
        else:
            shutil.copy(src, dest / name)
    return dest


def _env():
    # the rules call the `gearstudy` entry point of the interpreter running the tests
    return {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}


def _run(workdir: Path, *args, timeout=600):
    return subprocess.run(SNAKEMAKE + ["--cores", "2", *args], cwd=workdir, capture_output=True,
                          text=True, timeout=timeout, env=_env())


def _tables(workdir: Path) -> dict:
    """Every table of a run (bytes), by path relative to results/."""
    res = workdir / "results"
    return {str(p.relative_to(res)): p.read_bytes() for p in sorted(res.rglob("*"))
            if p.suffix in (".parquet", ".csv") and "chunks" not in p.parts}


def _jobs(dry_run_stdout: str) -> list[str]:
    """(rule, wildcards) of each job a dry run would execute."""
    jobs, rule = [], None
    for line in dry_run_stdout.splitlines():
        if line.startswith("rule ") and line.rstrip().endswith(":"):
            rule = line[5:].rstrip(":").strip()
            jobs.append(rule)
        elif rule and line.strip().startswith("wildcards:"):
            jobs[-1] = f"{rule} {line.split(':', 1)[1].strip()}"
    return jobs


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
    # the nolds cross-check measures something (it was −inf for all three): the sign of λ1 at least
    assert np.isfinite(figs["nolds_lle_per_s"]).all() and (np.sign(figs["nolds_lle_per_s"]) == np.sign(figs["lle_per_s"])).all()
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
        assert re.search(r": (\d+)/\1 done, .* /s", log.read_text())  # the progress line of the last case


def test_periodic_orbit_outputs(study):
    """Continuation, atlas and their report section (issue 13) on the tiny test config."""
    workdir, _ = study
    res = workdir / "results"
    config = yaml.safe_load((res / "config.resolved.yaml").read_text())
    branches = pd.read_parquet(res / "continuation/branches.parquet")
    bifs = pd.read_parquet(res / "continuation/bifurcations.parquet")
    assert len(pd.read_csv(res / "continuation/branches.csv")) == len(branches) > 0
    assert set(branches["run"]) == {"b0"} and set(branches["window"]) == {0, 1}
    assert branches["stable"].all() and (branches["mu_max_abs"] < 1).all()
    assert set(bifs["type"]) <= {"fold", "period-doubling", "neimark-sacker", "grazing"}
    assert not (bifs["type"] == "fold").any()  # the paper's pair: nearly linear, no jump
    atlas = pd.read_parquet(res / "atlas.parquet")
    a = config["atlas"]
    assert len(atlas) == a["speed_rpm"]["points"] * a["backlash_m"]["points"]
    assert set(atlas["regime"]) <= REGIMES and atlas["case_id"].is_unique
    for name in ("frequency_response_1", "frequency_response_2", "regime_atlas"):
        assert (res / "figures" / f"{name}.svg").stat().st_size > 5000
    claims = json.loads((res / "claims.json").read_text())
    assert claims[-1]["claim"].startswith("One steady state per backlash") and claims[-1]["holds"] == "yes"
    text = _report_text(workdir / "report/output/report.html")
    assert "Periodic orbits and bifurcations" in text and "Regime atlas over speed and backlash" in text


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


def test_plain_snakemake_uses_the_workflow_profile(tmp_path):
    workdir = _copy_workflow(tmp_path)
    proc = subprocess.run(SNAKEMAKE + ["-n"], cwd=workdir, capture_output=True, text=True, timeout=300,
                          env=_env())
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Using workflow specific profile profiles/default" in proc.stderr


def test_results_are_readable_by_group_and_others(study):
    workdir, _ = study
    files = [p for d in ("results", "report/output") for p in (workdir / d).rglob("*") if p.is_file()]
    assert len(files) > 30
    closed = [str(p) for p in files if stat.S_IMODE(p.stat().st_mode) & 0o044 != 0o044]
    assert not closed


def test_sigkill_midway_then_unlock_and_rerun_gives_identical_tables(study, tmp_path):
    """A hard kill (power loss, OOM): kill -9 the whole run mid-way, `snakemake --unlock`, run again;
    the profile's rerun-incomplete redoes the interrupted jobs and the tables match a clean run."""
    reference, _ = study
    workdir = _copy_workflow(tmp_path)
    proc = subprocess.Popen(SNAKEMAKE + ["--configfile", "config/test.yaml"], cwd=workdir, env=_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    bench = workdir / "logs" / "benchmarks"
    try:  # kill once a few jobs are done and others are running
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and proc.poll() is None:
            if bench.is_dir() and len(list(bench.glob("*.tsv"))) >= 3:
                break
            time.sleep(0.2)
        assert proc.poll() is None, "the run ended before it could be killed"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert not (workdir / "results" / "cases.parquet").exists()
    assert _run(workdir, "--unlock", "--configfile", "config/test.yaml").returncode == 0
    rerun = _run(workdir, "--configfile", "config/test.yaml")
    assert rerun.returncode == 0, rerun.stderr[-3000:]
    assert _tables(workdir) == _tables(reference)


def test_editing_one_sweep_reruns_only_that_sweep(study):
    workdir, _ = study
    config = yaml.safe_load((workdir / "config/test.yaml").read_text())
    config["bifurcation"]["cm"]["points"] += 1
    (workdir / "config/one_sweep.yaml").write_text(yaml.safe_dump(config))
    proc = _run(workdir, "--configfile", "config/one_sweep.yaml", "-n")
    assert proc.returncode == 0, proc.stderr[-2000:]
    jobs = _jobs(proc.stdout)
    simulated = sorted(j for j in jobs if j.split()[0] in ("simulate_grid", "speed_sweep", "figure_case",
                                                           "bifurcation"))
    assert simulated == ["bifurcation sweep=cm"], jobs
    # the sweep's figure is drawn by the orbits family's job; the other figure jobs stay
    assert {"figures_orbits", "provenance", "report"} <= set(jobs) and "claims" not in jobs and "tables" not in jobs
    assert not {"figures_cases", "figures_maps"} & set(jobs), jobs


def test_one_config_change_reruns_only_what_depends_on_it(study):
    workdir, _ = study
    config = yaml.safe_load((workdir / "config/test.yaml").read_text())
    config["nolds"]["max_samples"] = 1400
    (workdir / "config/changed.yaml").write_text(yaml.safe_dump(config))
    proc = _run(workdir, "--configfile", "config/changed.yaml", "-n")
    assert proc.returncode == 0, proc.stderr[-2000:]
    rules = {j.split()[0] for j in _jobs(proc.stdout)}
    assert "figure_case" in rules
    assert not rules & {"simulate_grid", "speed_sweep", "bifurcation"}, rules


def test_a_results_tree_from_other_compiled_code_reruns_only_the_warm_job(study):
    """After a kernel edit, a module move or a numba upgrade numba's cache is empty: the warm job
    must run again (its sentinel records the compiled code's key), the results need not."""
    from gearstudy import warm

    workdir, _ = study
    [record] = [p for p in (workdir / ".snakemake/metadata").iterdir()
                if json.loads(p.read_text()).get("rule") == "numba_warm"]
    meta = json.loads(record.read_text())

    assert repr(warm.cache_key()) in meta["params"]
    original = record.read_text()
    try:
        meta["params"] = [p for p in meta["params"] if p != repr(warm.cache_key())] + ["'0123456789abcdef'"]
        record.write_text(json.dumps(meta))
        proc = _run(workdir, "--configfile", "config/test.yaml", "-n")
        assert proc.returncode == 0, proc.stderr[-2000:]
        simulated = {j.split()[0] for j in _jobs(proc.stdout)}
        assert "numba_warm" in simulated
        assert not simulated & {"simulate_grid", "speed_sweep", "figure_case", "bifurcation", "tables"}, simulated
    finally:
        record.write_text(original)


def test_the_cache_key_follows_the_compiled_modules(tmp_path):
    from gearstudy import warm

    pkg = Path(warm.__file__).resolve().parent
    for name in warm.COMPILED:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes((pkg / name).read_bytes())
    assert warm.cache_key(tmp_path) == warm.cache_key()
    (tmp_path / warm.COMPILED[0]).write_bytes(b"# edited\n" + (pkg / warm.COMPILED[0]).read_bytes())
    assert warm.cache_key(tmp_path) != warm.cache_key()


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


# ---------------------------------------------------------------- a second, non-paper study (issue 14)

@pytest.fixture(scope="module")
def own_pair(study):
    """config/own_pair_test.yaml (a researcher's own pair, contact-only mesh damping, exponents
    written 1e5, speed grid and two sweeps off) run in the same directory after the test study."""
    workdir, _ = study
    proc = _run(workdir, "--configfile", "config/own_pair_test.yaml")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return workdir, proc


def _report_text(path: Path) -> str:
    import html as _html
    import re

    page = re.sub(r"<style>.*?</style>", "", path.read_text(encoding="utf-8"), flags=re.S)
    page = re.sub(r'src="data:[^"]*"', "", page)
    return _html.unescape(re.sub(r"\s+", " ", re.sub(r"<[^>]+>", "", page)))


def test_own_pair_study_has_its_own_directories_and_provenance(own_pair):
    workdir, proc = own_pair
    res = workdir / "results" / "own_pair"
    assert (workdir / "report/output/own_pair/report.html").stat().st_size > 50_000
    assert (workdir / "report/output/own_pair/report.pdf").read_bytes().startswith(b"%PDF")
    # sections switched off: no speed grid, no backlash/speed sweeps, no claims
    assert not (res / "speed.parquet").exists() and not (res / "claims.json").exists()
    assert sorted(p.name for p in (res / "bifurcation").glob("*.parquet")) == ["cm.parquet"]
    assert sorted(p.stem for p in (res / "figures").glob("*.svg")) == sorted(
        ["b30", "b50", "regime_map", "lle_map", "motion_map", "amplitude_vs_backlash", "convergence",
         "bifurcation_cm", "km_var_cases"])
    # the first study's results are untouched and not mixed in
    assert (workdir / "results/figures/fig2.svg").is_file() and not (res / "figures/fig2.svg").exists()
    # provenance counts this study's jobs only (every benchmarked job upstream of its report)
    prov = json.loads((res / "provenance.json").read_text())
    bench = [p for p in (workdir / "logs/own_pair/benchmarks").glob("*.tsv") if p.name != "report.tsv"]
    # numba_warm, the sanity panel, the study's 6 simulation and table jobs and its 3 figure families
    assert prov["jobs"] == len(bench) == 11
    assert {"numba_warm", "sanity", "figures_cases", "figures_maps", "figures_orbits"} <= {p.stem for p in bench}
    first = json.loads((workdir / "results/provenance.json").read_text())
    assert first["jobs"] > prov["jobs"]


def test_own_pair_report_is_not_written_for_the_paper(own_pair):
    from gearstudy.config.study import PAPER

    workdir, _ = own_pair
    text = _report_text(workdir / "report/output/own_pair/report.html")
    assert "reproduction" not in text.lower()
    assert "Figure cases of this configuration: Own pair z20/z40" in text
    assert "claims" not in text.lower()          # no claims table, no claims finding
    assert "50 Hz" not in text and "assumed speed" not in text and "Figs." not in text
    assert PAPER["title"] in text                # the model is still the paper's eq. (6): cited by title
    page = (workdir / "report/output/own_pair/report.html").read_text(encoding="utf-8")

    import re

    def source(sym_html):
        m = re.search(re.escape(f'<td class="sym">{sym_html}</td>') + r'.*?<span class="src src-(\w+)">', page, re.S)
        return m.group(1) if m else None

    assert source("<var>z</var><sub>1</sub>") == "override"
    assert source("<var>k</var><sub>t1</sub>") == "override"
    assert source("<var>e</var><sub>m</sub>") == "paper"           # not set: the paper's value
    assert source("<var>b</var>") == "override"                     # the user's backlash values
    assert source("<var>n</var><sub>1</sub>") == "override"         # set in the config: not an assumption
    assert source("<var>k</var><sub>var</sub>") == "extension"
    assert "Sanity panel" in text and "natural frequencies, teeth in contact" in text


def test_own_pair_contact_only_damping_passes_the_trace_check(own_pair):
    workdir, _ = own_pair
    figs = pd.read_parquet(workdir / "results/own_pair/figure_cases.parquet")
    rel = (figs["lyapunov_sum_per_s"] / figs["trace_per_s"] - 1.0).abs()
    assert (rel < 0.01).all(), rel
    assert ((figs["contact_fraction"] > 0) & (figs["contact_fraction"] < 1)).all()

"""The workflow gives the same tables on SLURM as locally.

Copies the workflow (Snakefile, workflow/, config/) twice into a temporary
directory, runs config/test.yaml once with ``snakemake --cores 2`` and once
through snakemake-executor-plugin-slurm on a one-node SLURM cluster started by
``tests/slurm/run_local_cluster.sh``, and compares every ``results/**/*.csv``.

It runs in CI (``CI`` set, as ``.ci/run`` does) and on request (``GEARSTUDY_SLURM=1``); the
README's test command on a workstation skips it with that reason (it takes about 3 minutes of the
suite's 8). Needs root and apt-get (to install slurm-wlm and munge) or an existing slurm-wlm/munge
installation; without them it is skipped with the reason, unless ``CI`` is set: CI must prove
SLURM, so there it fails instead. ``GEARSTUDY_SKIP_SLURM=1`` skips it even in CI.

Environment:
  GEARSTUDY_SLURM=1               run it outside CI
  GEARSTUDY_SKIP_SLURM=1          skip (reported as skipped, with this reason)
  GEARSTUDY_SLURM_REPO=DIR        take the workflow from DIR instead of this repository
  GEARSTUDY_SLURM_TIMEOUT=SECONDS limit for each of the two runs (default 1800)
  GEARSTUDY_SLURM_TARGETS="a b"   snakemake targets for both runs (default: the default target)
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [  # the slurm and slow markers are set in tests/conftest.py
    pytest.mark.skipif(os.environ.get("GEARSTUDY_SKIP_SLURM") == "1",
                       reason="GEARSTUDY_SKIP_SLURM=1: SLURM end-to-end test skipped on request"),
    pytest.mark.skipif(not (os.environ.get("CI") or os.environ.get("GEARSTUDY_SLURM") == "1"),
                       reason="the SLURM end-to-end test runs in CI (CI=1) or on request (GEARSTUDY_SLURM=1)"),
]

HERE = Path(__file__).resolve().parent
SCRIPT = HERE / "run_local_cluster.sh"
REPO = Path(os.environ.get("GEARSTUDY_SLURM_REPO") or HERE.parents[1]).resolve()
CONFIG = "config/test.yaml"
# What makes up the workflow; "report" is copied too when the repository has it.
REQUIRED = ("Snakefile", "workflow", "config")
OPTIONAL = ("report",)
TIMEOUT_S = int(os.environ.get("GEARSTUDY_SLURM_TIMEOUT", "1800"))
SLURM_BINARIES = ("slurmctld", "slurmd", "sbatch", "squeue", "munged")
# Targets for both runs (default: the workflow's default target).
TARGETS = os.environ.get("GEARSTUDY_SLURM_TARGETS", "").split()


def _ignore(directory: str, names: list[str]) -> set[str]:
    """Leave out earlier outputs and caches when copying the workflow."""
    skip = {".snakemake", "results", "logs", "__pycache__"}
    if Path(directory).resolve() == (REPO / "report").resolve():
        skip.add("output")  # report/output/: rendered reports
    return skip.intersection(names)


def _cannot(reason: str) -> None:
    """Where a cluster cannot be set up: skip with the reason on a laptop, fail in CI (CI set)."""
    (pytest.fail if os.environ.get("CI") else pytest.skip)(reason)


def _require_cluster_prerequisites() -> None:
    """Skip (fail in CI) with the reason when the cluster cannot be set up."""
    if os.geteuid() != 0:
        _cannot(
            "the SLURM test must run as root: run_local_cluster.sh installs "
            "slurm-wlm/munge with apt-get and starts munged, slurmctld and slurmd "
            f"(euid is {os.geteuid()}). Set GEARSTUDY_SKIP_SLURM=1 to skip it on purpose."
        )
    have_slurm = all(shutil.which(b) for b in SLURM_BINARIES)
    if not have_slurm and shutil.which("apt-get") is None:
        _cannot(
            "apt-get is not available and slurm-wlm/munge are not installed "
            f"(missing: {[b for b in SLURM_BINARIES if not shutil.which(b)]}); "
            "the SLURM test needs a Debian-like system. "
            "Set GEARSTUDY_SKIP_SLURM=1 to skip it on purpose."
        )
    missing = [p for p in REQUIRED + (CONFIG,) if not (REPO / p).exists()]
    if missing:
        pytest.fail(f"workflow incomplete in {REPO}: missing {missing}")
    if not (REPO / "workflow/profiles/slurm/config.yaml").is_file():
        pytest.fail(f"no SLURM profile at {REPO}/workflow/profiles/slurm/config.yaml")


def _copy_workflow(dest: Path) -> Path:
    dest.mkdir(parents=True)
    for name in REQUIRED + OPTIONAL:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=_ignore)
        elif src.is_file():
            shutil.copy2(src, dest / name)
    return dest


_PKG_SNAPSHOT: list[Path] = []


def _snapshot_package(dest: Path) -> None:
    """Copy the gearstudy package once, so that both runs import the same code
    even while the repository is being edited (the editable install would
    pick up every edit, and a change between the two runs would show up as a
    difference). The copy goes first on PYTHONPATH, which sbatch passes on."""
    if not (REPO / "gearstudy").is_dir():
        return
    # report/ too: the package finds its templates beside itself (../report).
    for name in ("gearstudy", *OPTIONAL):
        if (REPO / name).is_dir():
            shutil.copytree(REPO / name, dest / name, ignore=_ignore)
    _PKG_SNAPSHOT[:] = [dest]


_PLUGIN_DIR: list[Path] = []


def _install_plugin(dest: Path) -> None:
    """The executor plugin (the `slurm` extra of pyproject.toml) goes into a directory of its
    own, on PYTHONPATH for the cluster run only: installed beside snakemake it runs
    `scontrol show config` whenever snakemake starts, which takes ~9 s on a machine with
    slurm-wlm installed and no controller running, and would slow every other run."""
    import importlib.util
    import tomllib

    if importlib.util.find_spec("snakemake_executor_plugin_slurm"):
        return  # already installed (pip install -e '.[slurm]')
    extra = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["optional-dependencies"]["slurm"]
    # its own dependencies beyond what snakemake already brings
    extra = [*extra, "snakemake-executor-plugin-slurm-jobstep", "throttler"]
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(dest), *extra],
                   check=True, stdin=subprocess.DEVNULL)
    _PLUGIN_DIR[:] = [dest]


def _env(slurm: bool = False) -> dict[str, str]:
    bindir = str(Path(sys.executable).parent)
    env = dict(os.environ)
    env["PATH"] = bindir + os.pathsep + env.get("PATH", "")
    env["SNAKEMAKE"] = str(Path(bindir) / "snakemake")
    extra = [str(p) for p in _PKG_SNAPSHOT[:1] + (_PLUGIN_DIR if slurm else [])]
    if extra:
        env["PYTHONPATH"] = os.pathsep.join(extra + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    return env


def _run(cmd: list[str], cwd: Path, log: Path, slurm: bool = False) -> None:
    """Run cmd with output to log; stop it with SIGTERM (so that the cluster
    script cancels its jobs and stops its daemons) when it overruns."""
    with log.open("w") as out:
        proc = subprocess.Popen(
            cmd, cwd=cwd, env=_env(slurm), stdout=out, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
        )
        try:
            rc = proc.wait(timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=120)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            pytest.fail(f"{cmd[0]} did not finish in {TIMEOUT_S} s; log {log}:\n{_tail(log)}")
    if rc != 0:
        pytest.fail(f"{' '.join(cmd)} exited with {rc}; log {log}:\n{_tail(log)}")


def _tail(log: Path, lines: int = 60) -> str:
    return "\n".join(log.read_text(errors="replace").splitlines()[-lines:])


def _tables(workdir: Path) -> dict[str, Path]:
    results = workdir / "results"
    return {str(p.relative_to(results)): p for p in sorted(results.rglob("*.csv"))}


def test_slurm_run_matches_local_run(tmp_path: Path) -> None:
    _require_cluster_prerequisites()
    _snapshot_package(tmp_path / "pkg")
    _install_plugin(tmp_path / "plugin")
    local = _copy_workflow(tmp_path / "local")
    cluster = _copy_workflow(tmp_path / "slurm")

    # Targets go first: --configfile takes several values and would eat them.
    _run([_env()["SNAKEMAKE"], *TARGETS, "--cores", "2", "--configfile", CONFIG],
         local, tmp_path / "local.log")
    _run(["bash", str(SCRIPT), str(cluster), CONFIG, *TARGETS], cluster, tmp_path / "slurm.log", slurm=True)

    # The jobs really went through SLURM (not a silent local fallback).
    log = (tmp_path / "slurm.log").read_text(errors="replace")
    assert "has been submitted with SLURM jobid" in log, _tail(tmp_path / "slurm.log")
    # ... and imported the snapshot of the package.
    if _PKG_SNAPSHOT:
        probe = subprocess.run(
            [sys.executable, "-c", "import gearstudy; print(gearstudy.__file__)"],
            cwd=cluster, env=_env(), capture_output=True, text=True, check=True)
        assert probe.stdout.strip().startswith(str(_PKG_SNAPSHOT[0])), probe.stdout

    local_tables, cluster_tables = _tables(local), _tables(cluster)
    assert "cases.csv" in local_tables, f"local run wrote no results/cases.csv: {sorted(local_tables)}"
    assert sorted(cluster_tables) == sorted(local_tables)

    import pandas as pd

    differing = []
    for name, path in local_tables.items():
        other = cluster_tables[name]
        if path.read_bytes() == other.read_bytes():
            continue
        a, b = pd.read_csv(path), pd.read_csv(other)
        try:
            pd.testing.assert_frame_equal(a, b, check_exact=True)
        except AssertionError as err:
            differing.append(f"results/{name}: {err}")
        else:
            differing.append(f"results/{name}: same values, different bytes")
    assert not differing, "SLURM and local results differ:\n" + "\n".join(differing)

"""Provenance of a run: code version, environment, config hash, timing (kept out of data files)."""
from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path

PACKAGES = ("gearstudy", "numpy", "scipy", "pandas", "pyarrow", "matplotlib", "numba", "nolds",
            "jinja2", "snakemake", "weasyprint")


def _git(*args) -> str | None:
    try:
        out = subprocess.run(["git", *args], capture_output=True, text=True, timeout=10,
                             cwd=Path(__file__).resolve().parent)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _timing(benchmarks) -> dict:
    """Job count, summed job time and wall span (first job's start to last job's end) from the
    Snakemake `benchmark:` files of this run's jobs (the paths the rule declares, nothing else)."""
    rows = []
    for path in map(Path, benchmarks):
        lines = path.read_text().splitlines()
        if len(lines) >= 2:
            seconds = float(lines[1].split("\t")[0])
            end = path.stat().st_mtime
            rows.append((end - seconds, end, seconds))
    if not rows:
        return {"jobs": 0, "job_time_s": None, "wall_time_s": None}
    return {"jobs": len(rows), "job_time_s": round(sum(s for *_, s in rows), 3),
            "wall_time_s": round(max(e for _, e, _ in rows) - min(s for s, _, _ in rows), 3)}


def collect(config: dict, benchmarks=()) -> dict:
    """Code version, environment, config hash and the timing of the jobs whose ``benchmarks``
    (Snakemake benchmark files) are given."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {
        "git_commit": _git("rev-parse", "HEAD"),
        "git_dirty": None if status is None else bool(status),
        "packages": versions,
        "config_sha256": hashlib.sha256(json.dumps(config, sort_keys=True).encode()).hexdigest(),
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "cpu_count": os.cpu_count(),
        "numba_threads": os.environ.get("NUMBA_NUM_THREADS"),
        "run_date_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        **_timing(benchmarks),
    }

"""The workflow passes Snakemake's own linter (rules and helpers apart, no absolute paths, logs...),
for the default study and for the studies that include more rules (the envelope study's, a train's)."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("configfile", [None, "config/envelope.yaml", "config/wind_turbine.yaml"],
                         ids=["default", "envelope", "wind-turbine-train-with-envelope"])
def test_snakemake_lint_finds_nothing(configfile):
    exe = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
    cmd = [exe, "--lint"] + (["--configfile", configfile] if configfile else [])
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and "Lints for" not in proc.stdout + proc.stderr, (proc.stdout + proc.stderr)[-3000:]

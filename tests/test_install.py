"""A non-editable install (the wheel) carries the report's template and stylesheet and renders the
report from outside the checkout."""
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from test_report import write_fake_results

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_renders_the_report_outside_the_checkout(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    shutil.copytree(ROOT / "gearstudy", src / "gearstudy", ignore=shutil.ignore_patterns("__pycache__"))
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run(pip + ["wheel", "--no-deps", "-w", str(tmp_path / "dist"), str(src)], check=True,
                   timeout=300, capture_output=True)
    wheel, = (tmp_path / "dist").glob("gearstudy-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"gearstudy/report/templates/template.html.j2", "gearstudy/report/templates/style.css"} <= names

    site = tmp_path / "site"  # the wheel installed on its own; dependencies come from this venv
    subprocess.run(pip + ["install", "--no-deps", "--target", str(site), str(wheel)], check=True,
                   timeout=300, capture_output=True)
    res = write_fake_results(tmp_path / "run" / "results")
    env = {**os.environ, "PYTHONPATH": str(site)}
    where = subprocess.run([sys.executable, "-c", "import gearstudy.config.study as c, gearstudy.report as r; "
                            "print(r.__file__); print(c.report_files()['template'])"],
                           cwd=tmp_path / "run", env=env, capture_output=True, text=True, check=True)
    assert all(line.startswith(str(site)) for line in where.stdout.split()), where.stdout
    out = tmp_path / "run" / "out"
    proc = subprocess.run([sys.executable, "-m", "gearstudy.report", str(res), str(out / "r.html"),
                           str(out / "r.pdf")], cwd=tmp_path / "run", env=env, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (out / "r.html").stat().st_size > 20_000 and (out / "r.pdf").read_bytes().startswith(b"%PDF")

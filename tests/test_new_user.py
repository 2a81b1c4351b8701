"""What a new user meets (issue 34): every finding as a test that failed on the code before it.

Bad files and overrides give one line and exit 2; counts take 1e6; Ctrl-C exits 130 leaving no
file; a case that does not converge has its own exit status; the version, the help text, the
Benettin cross-check, the pair file.
"""
from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "gearstudy.cli"]
TRAIN = str(ROOT / "config/trains/two_stage.yaml")


def run(*args, **kw):
    return subprocess.run(CLI + [str(a) for a in args], capture_output=True, text=True, **kw)


def one_line(proc, fragment, status=2):
    assert proc.returncode == status, (proc.returncode, proc.stderr[-2000:])
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gearstudy: error: ") and fragment in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


# ---------------------------------------------------------------- train and pair files

def test_a_binary_train_file_is_one_line(tmp_path):
    binary = tmp_path / "b.yaml"
    binary.write_bytes(Path(sys.executable).read_bytes()[:4096])
    one_line(run("case", "--train", binary), "train file b.yaml: not a text file (UTF-8)")
    from gearstudy import InputError, load_train

    with pytest.raises(InputError, match="not a text file"):
        load_train(binary)


@pytest.mark.parametrize("path, fragment", [
    ("{tmp}", "is a directory, not a file"),
    ("/dev/null", "is not a regular file"),
    ("{tmp}/missing.yaml", "does not exist"),
])
def test_a_train_path_that_is_no_file_says_what_it_is(tmp_path, path, fragment):
    one_line(run("case", "--train", path.format(tmp=tmp_path)), fragment)


def test_malformed_yaml_gives_line_and_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("bodies: {a: {inertia: 1}\nmeshes: [\n")
    one_line(run("case", "--train", bad), "not valid YAML: did not find expected ',' or '}' at line 2, column 1")


def test_an_unknown_top_level_key_is_found_before_a_large_file_is_parsed(tmp_path):
    """The key is checked on the text first (its line is named), so the cost does not grow with
    the file; a file over the size limit is refused before it is read."""
    from gearstudy.core import yamlfile

    big = tmp_path / "big.yaml"
    body = "".join(f"  b{i}: {{inertia: 1.0}}\n" for i in range(60_000))
    big.write_text("bodies:\n" + body + "bogus: 1\n")
    assert big.stat().st_size < yamlfile.MAX_BYTES
    one_line(run("case", "--train", big), "line 60002: bogus: unknown key: allowed bodies")
    huge = tmp_path / "huge.yaml"
    with huge.open("wb") as fh:
        fh.truncate(yamlfile.MAX_BYTES + 1)
    one_line(run("case", "--train", huge), f"allowed <= {yamlfile.MAX_BYTES} bytes")


def test_an_override_error_names_the_override_not_the_file():
    proc = run("case", "--train", TRAIN, "--set", "stage1.km=-1")
    one_line(proc, "--set stage1.km=-1: meshes[0] (stage1).km = -1.0 is out of range")
    assert "two_stage.yaml" not in proc.stderr


def test_a_pair_in_a_file(tmp_path):
    pair = tmp_path / "pair.yaml"
    pair.write_text("backlash_m: 3.2e-5\nspeed_rpm: 240\nmesh_damping: contact\n")
    out = json.loads(run("case", "--config", pair, "--json").stdout)
    assert out["backlash_m"] == 3.2e-5 and out["speed_rpm"] == 240.0 and out["mesh_damping"] == "contact"
    over = json.loads(run("case", "--config", pair, "--set", "speed_rpm=300", "--json").stdout)
    assert over["speed_rpm"] == 300.0 and over["backlash_m"] == 3.2e-5
    pair.write_text("backlash: 3.2e-5\n")
    one_line(run("case", "--config", pair), "pair file pair.yaml: line 1: backlash: unknown key: allowed z1")
    pair.write_text("backlash_m: -1\n")
    one_line(run("case", "--config", pair), "pair file pair.yaml: parameter 'backlash_m' = -1 is out of range")


# ---------------------------------------------------------------- the command line

def test_version_and_help_in_plain_text():
    from gearstudy import __version__

    assert run("--version").stdout.strip() == f"gearstudy {__version__}"
    for args in ((), ("case",), ("sweep",), ("continue",)):
        text = run(*args, "--help").stdout
        assert text and ":class:" not in text and ":func:" not in text and "``" not in text, args


def test_counts_accept_exponent_form(tmp_path):
    out = tmp_path / "s.parquet"
    proc = run("sweep", "--param", "backlash_m", "--from", "0", "--to", "4e-5", "--points", "1e1", "--out", out)
    assert proc.returncode == 0, proc.stderr
    import pandas as pd

    assert len(pd.read_parquet(out)) == 20
    one_line(run("sweep", "--param", "backlash_m", "--from", "0", "--to", "4e-5", "--points", "1.5", "--out", out),
             "--points: 1.5 is not a whole number")


def test_ctrl_c_exits_130_and_leaves_no_file(tmp_path):
    out = tmp_path / "s.parquet"
    # as from a terminal: a suite started in the background (`cmd &` in a script) hands its children
    # SIGINT ignored, and Python keeps it ignored, so the sweep starts with the default restored
    default_sigint = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
                      "os.execv(sys.executable, [sys.executable, '-m', 'gearstudy.cli', *sys.argv[1:]])")
    proc = subprocess.Popen([sys.executable, "-c", default_sigint, "sweep", "--param", "backlash_m", "--from", "0",
                             "--to", "1e-4", "--points", "1e5", "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = []
    pump = threading.Thread(target=lambda: err.extend(iter(lambda: proc.stderr.read(1), "")), daemon=True)
    pump.start()
    # interrupt once the sweep runs (its progress counts cases; 2·10⁵ points take minutes): on a busy
    # machine the start-up (imports, numba's cache) took longer than a fixed wait
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not re.search(r"\| *[1-9][0-9]*/200000", "".join(err)):
        time.sleep(0.2)
    assert proc.poll() is None
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=120)
    pump.join(10)
    stderr = "".join(err)
    assert proc.returncode == 130, stderr[-2000:]
    assert stderr.rstrip().endswith("gearstudy: interrupted") and "Traceback" not in stderr
    assert list(tmp_path.iterdir()) == []


def test_a_case_that_does_not_converge_has_its_own_exit_status():
    proc = run("case", "--no-shooting", "--max-transient-s", "0.05", "--no-lyapunov", "--json")
    assert proc.returncode == 4, proc.stderr
    out = json.loads(proc.stdout)
    assert out["status"] == "not converged" and out["message"]
    assert proc.stderr.startswith("gearstudy: not converged: ")


def test_no_lyapunov_says_not_computed():
    text = run("case", "--no-lyapunov").stdout
    assert "LLE not computed" in text and "nan" not in text.split("\n")[0]


def test_the_benettin_check_is_printed_and_in_the_json():
    text = run("case", "--benettin-check").stdout.splitlines()[0]
    assert "(Benettin −" in text.replace("-", "−")
    out = json.loads(run("case", "--benettin-check", "--json").stdout)
    floquet, benettin, err = out["lle"], out["benettin_lle_per_s"], out["benettin_lle_error_per_s"]
    assert err > 0 and abs(benettin - floquet) <= 3 * err + 0.01 * abs(floquet)
    plain = json.loads(run("case", "--json").stdout)
    assert plain["benettin_lle_per_s"] is None and plain["benettin_lle_error_per_s"] is None

"""`gearstudy warm` on an empty numba cache: the pipeline's cold start.

Its helper process compiles the propagation loop's helpers with the signatures of
``kernel.loop_helpers``; if one drifts from what the loop passes, the loop compiles that helper a
second time (only slower, which no other test would notice).  After warm, a default case loads
everything and compiles nothing.
"""
from __future__ import annotations

import os
import subprocess
import sys

FIRST_CASE = """
from numba.core import event
rec = event.install_recorder("numba:compile")
with rec as events:
    from gearstudy.params import GearPair
    from gearstudy.solver import simulate
    simulate(GearPair())
print(sorted({e.data["dispatcher"].py_func.__name__ for _, e in events.buffer if e.is_start}))
"""


def test_cold_warm_compiles_each_loop_helper_once_and_a_case_then_compiles_nothing(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    warm = subprocess.run([sys.executable, "-m", "gearstudy.warm", "--no-ramp"], env=env, capture_output=True,
                          text=True, timeout=600)
    assert warm.returncode == 0, warm.stderr
    assert "stale" not in warm.stderr, warm.stderr
    case = subprocess.run([sys.executable, "-c", FIRST_CASE], env=env, capture_output=True, text=True, timeout=300)
    assert case.returncode == 0, case.stderr
    assert case.stdout.strip() == "[]", f"compiled after warm: {case.stdout}"

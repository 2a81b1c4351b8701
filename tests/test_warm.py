"""`gearstudy warm` on an empty numba cache: the pipeline's cold start.

Its helper process compiles the propagation loop's helpers with the signatures of
``kernel.loop_helpers``; if one drifts from what the loop passes, the loop compiles that helper a
second time (only slower, which no other test would notice).  After warm, a default case loads
everything and compiles nothing, and so do a train and a long-period train: arrays of another
layout or writability would compile the whole loop again for them (20 s).
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

# a default case, a train that shoots and one whose T0 is too long for shooting (long-window
# fallback, non-tabulated phases): their arrays have the pair's types, so none compiles anything
FIRST_CASES = """
from numba.core import event
rec = event.install_recorder("numba:compile")
with rec as events:
    from gearstudy.config.study import load_config, study_train
    from gearstudy.gearbox.params import GearPair
    from gearstudy.dynamics.solver import simulate
    from gearstudy.gearbox.train_file import load_train
    simulate(GearPair())
    simulate(load_train("config/trains/two_stage.yaml"))
    simulate(study_train(load_config("config/wind_turbine.yaml")), samples_per_period=16, long_transient_s=0.01,
             long_window_s=0.01, lyapunov_window_s=0.01, lyapunov_max_s=0.01)
print(sorted({e.data["dispatcher"].py_func.__name__ for _, e in events.buffer if e.is_start}))
"""


def test_cold_warm_compiles_each_loop_helper_once_and_cases_then_compile_nothing(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    warm = subprocess.run([sys.executable, "-m", "gearstudy.warm", "--no-ramp"], env=env, capture_output=True,
                          text=True, timeout=600)
    assert warm.returncode == 0, warm.stderr
    assert "stale" not in warm.stderr, warm.stderr
    case = subprocess.run([sys.executable, "-c", FIRST_CASES], env=env, capture_output=True, text=True, timeout=300,
                          cwd=REPO)
    assert case.returncode == 0, case.stderr
    assert case.stdout.strip() == "[]", f"compiled after warm: {case.stdout}"

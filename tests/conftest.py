"""The suite's markers, set in one place, and its session set-up.

``python -m pytest -q -m "not slow"`` is the README's test command and the inner loop; CI runs
``python -m pytest -q -m slow`` as well (pytest-xdist spreads the modules over the cores). Every test
below is marked ``slow`` here (not in its file) because it re-runs a pipeline, a package install, a cluster, or integrates with
the independent reference for seconds; what is left still catches the mutation audit's bugs
(``tests/mutations/run_audit.py --fast``).
"""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

# whole modules (path relative to the repository) and single tests (module::name, any parameters)
SLOW_MODULES = (
    "tests/test_workflow.py",           # the workflow end to end on config/test.yaml (minutes)
    "tests/test_workflow_train.py",     # a small gear-train study end to end
    "tests/test_install.py",            # a wheel built and installed in a fresh venv
    "tests/slurm/test_slurm.py",        # a one-node SLURM cluster
    "tests/test_lyapunov_literature.py",  # long generic Benettin runs (Lorenz, Linz-Sprott)
    "tests/test_reference_chaos.py",    # the reference integrator over hundreds of chaotic periods
    "tests/test_robustness.py",         # seeded physical-box cases against the reference
    "tests/test_warm.py",               # gearstudy warm on an empty numba cache (~20 s on two cores)
)
SLOW_TESTS = (
    "tests/regression/test_regimes.py::test_golden_rows_rederive_with_the_independent_integrator",
    "tests/test_chaos.py::test_chaotic_lle_benettin_vs_long_two_trajectories",
    "tests/test_chaos.py::test_chaotic_lle_benettin_vs_two_trajectories",
    "tests/test_reference_grazing.py::test_back_graze_rederived",
    "tests/test_solver.py::test_steady_state_vs_independent_integration",
    "tests/test_reference.py::test_linear_steady_state_matches_impedance_solution",
    "tests/test_reference.py::test_reference_lle_matches_floquet_on_period1_orbit",
    "tests/test_reference.py::test_tolerance_refinement_changes_little",
    "tests/test_free_shafts.py::test_free_shaft_pair_equals_sdof_from_its_own_start_physical_and_dimensionless",
    "tests/test_plots.py::test_reproducible_across_processes",
    "tests/test_claims_verdicts.py::test_report_verdicts_equal_claims_json",
    "tests/test_train_reference.py::test_train_matches_reference",  # 15 trains vs the reference (the _fast 3 stay)
    "tests/test_envelope_study.py::test_ramp_matches_the_independent_reference_with_the_same_ramp",
    "tests/test_envelope_study.py::test_envelope_pipeline_end_to_end",  # snakemake on a tiny envelope config
    "tests/test_te_harmonics.py::test_shipped_two_stage_with_harmonics_matches_the_reference",  # ~5 s reference
    "tests/test_te_harmonics.py::test_shipped_planetary_train_with_harmonics_matches_the_reference",  # ~10 s reference
    "tests/test_smooth_stiffness.py::test_phased_planetary_stage_with_smooth_stiffness_against_the_reference",  # ~17 s
    "tests/test_torque_ramp.py::test_free_planets_under_a_ramp_are_the_reference",  # ~11 s reference
    "tests/test_large_trains.py::test_a_200_mesh_chain_end_to_end_against_the_reference",  # ~70 s: 402 states
    "tests/test_train_box.py::test_the_box_is_answered",  # 9 trains of the box, 0.1–11 s each
    "tests/test_train_box.py::test_every_train_of_the_whole_box_is_answered",  # 120 trains (GEARSTUDY_TRAIN_BOX=1)
    "tests/test_train_box.py::test_a_long_fundamental_period_is_shot_at_the_end_of_its_budget",  # ~130 s
)
SLURM_MODULES = ("tests/slurm/",)


def pytest_collection_modifyitems(config, items):
    for item in items:
        module, _, name = item.nodeid.partition("::")
        base = name.split("[", 1)[0]
        if module in SLOW_MODULES or f"{module}::{base}" in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
        if module.startswith(SLURM_MODULES):
            item.add_marker(pytest.mark.slurm)


def pytest_sessionstart(session):
    """Compile the numba kernels once, before xdist starts its workers: they then load the
    cache instead of compiling side by side (a cold start is tens of seconds of CPU each)."""
    if hasattr(session.config, "workerinput") or session.config.getoption("collectonly"):
        return
    if getattr(session.config.option, "numprocesses", None) in (None, 0):
        return  # one process: it compiles on first use anyway
    subprocess.run([sys.executable, "-c", "import gearstudy.warm as w; w.main()"], check=False,
                   env={**os.environ})

"""Claims computed from the continuation tables (issue 13): the verdict of "one steady state per
backlash: no jump, no coexisting orbits" on hand-built branch and bifurcation tables."""
import pandas as pd

from gearstudy.analysis.claims import coexistence, continuation_claim


def _branch(run, branch, values, dmax, dmin, stable, backlash=2e-5, window=0):
    return [dict(run=run, window=window, backlash_m=backlash, branch=branch, period=1, point=i, param="speed_rpm",
                 value=v, stable=s, dte_min_m=lo, dte_max_m=hi, regime="no-impact", mu_max_abs=0.5 if s else 1.5)
            for i, (v, hi, lo, s) in enumerate(zip(values, dmax, dmin, stable))]


def _bifs(rows):
    cols = ["run", "window", "backlash_m", "branch", "period", "type", "param", "value", "tolerance",
            "dte_min_m", "dte_max_m", "regime", "mu_max_abs"]
    return pd.DataFrame([dict(zip(cols, r)) for r in rows], columns=cols)


def test_single_stable_branch_with_grazings_holds():
    br = pd.DataFrame(_branch("fig2", 0, [100, 110, 120, 130], [5e-5, 8e-5, 1e-4, 7e-5], [3e-5, 1e-5, -3e-5, 1e-5],
                              [True] * 4))
    bf = _bifs([("fig2", 0, 2e-5, 0, 1, "grazing", "speed_rpm", 112.0, 1e-6, 2e-5, 9e-5, "single-sided", 0.5)])
    claim = continuation_claim(br, bf)
    assert claim["holds"] == "yes"
    assert "Folds: 0" in claim["finding"] and "grazings: 1 (112 rpm)" in claim["finding"]
    assert "Coexisting stable orbits: none" in claim["finding"]
    assert coexistence(br).empty


def test_fold_and_coexisting_branches_do_not_hold():
    # an S-shaped response: a lower and an upper stable branch overlap over 120-140 rpm, joined by an
    # unstable middle branch between two folds
    rows = (_branch("fig2", 0, [100, 120, 140], [5e-5, 6e-5, 7e-5], [3e-5, 2.8e-5, 2.6e-5], [True] * 3)
            + _branch("fig2", 1, [140, 130, 120], [7e-5, 9e-5, 1.1e-4], [2.6e-5, 1e-5, -1e-5], [False] * 3)
            + _branch("fig2", 2, [120, 140, 160], [1.1e-4, 1.2e-4, 1.3e-4], [-1e-5, -2e-5, -3e-5], [True] * 3))
    br = pd.DataFrame(rows)
    bf = _bifs([("fig2", 0, 2e-5, 0, 1, "fold", "speed_rpm", 140.0, 1e-6, 2.6e-5, 7e-5, "no-impact", 1.0),
                ("fig2", 0, 2e-5, 2, 1, "fold", "speed_rpm", 120.0, 1e-6, -1e-5, 1.1e-4, "double-sided", 1.0)])
    co = coexistence(br)
    assert not co.empty and co["value"].min() == 120 and co["value"].max() == 140 and (co["orbits"] == 2).all()
    claim = continuation_claim(br, bf)
    assert claim["holds"] == "no"
    assert "Folds: 2 (120, 140 rpm)" in claim["finding"] and "120–140 rpm" in claim["finding"]


def test_coexistence_without_folds_in_the_window_still_does_not_hold():
    br = pd.DataFrame(_branch("b0", 0, [100, 150], [5e-5, 6e-5], [3e-5, 3e-5], [True, True])
                      + _branch("b0", 1, [100, 150], [1.2e-4, 1.3e-4], [-3e-5, -3e-5], [True, True]))
    assert continuation_claim(br, _bifs([]))["holds"] == "no"


def test_runs_are_not_compared_with_each_other():
    # the same speeds at two backlash values are two studies, not coexistence
    br = pd.DataFrame(_branch("fig2", 0, [100, 150], [5e-5, 6e-5], [3e-5, 3e-5], [True, True])
                      + _branch("fig3", 0, [100, 150], [9e-5, 9e-5], [1e-5, 1e-5], [True, True], backlash=3.2e-5))
    assert coexistence(br).empty
    assert continuation_claim(br, _bifs([]))["holds"] == "yes"

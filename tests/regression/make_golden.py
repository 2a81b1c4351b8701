#!/usr/bin/env python
"""Generate tests/regression/regimes.csv from tests/regression/cases.yaml.

Every row is computed by the independent reference integrator gearstudy/reference.py
(scipy DOP853, rtol 1e-12, region by region with event-located switches); nothing
here uses the gearstudy kernel or solver.

Usage
-----
    python tests/regression/make_golden.py               # (re)write regimes.csv
    python tests/regression/make_golden.py --check 5     # re-derive 5 rows, compare
    python tests/regression/make_golden.py --only fig2_b2e-5 --print
Options: --jobs N (processes, default 2), --csv PATH, --cases PATH.

Columns
-------
case_id, backlash_m, speed_rpm, overrides ("key=value;..." for parameters that differ
from the paper, empty for paper values; mesh_damping=contact may appear),
expected_regime (no-impact / single-sided / double-sided / no-contact),
expected_motion ("period-k", "quasi-periodic", "chaotic"), period (k, empty if not
periodic), dte_min_m, dte_max_m (exact extremes over the window), lle_per_s (largest
Lyapunov exponent: log|mu_max|/(kT) from the Floquet multipliers of the period-k
orbit; QR/Benettin estimate for non-periodic motion), impacts_drive, impacts_back
(entries into delta > b / delta < -b per mesh period, counted over a whole number of
periods k), boundary (True for the deliberate near-boundary set), margin, transient_s.

margin = min(|dte_min - b|, |dte_min + b|, |dte_max - b|) / (dte_max - dte_min): the
distance of the DTE extremes from the thresholds +-b that decide the regime (and the
impact counts), relative to the DTE range.  Normal rows have margin >= 0.02; boundary
rows have 0.005 <= margin <= 0.02 and sit deliberately close to one threshold.

Convergence: the transient (cases.yaml defaults.transient_s, >= 4 s because the
slowest decay rate of the model is only ~7-10 1/s) is doubled, up to twice, until the
Poincare points repeat with period k to a scaled drift <= CONV_TOL; a row that still
has not converged (or a non-periodic row whose LLE is clearly negative, i.e. a slow
transient) is refused: the script exits non-zero and writes nothing.

Output is deterministic: rows in cases.yaml order, floats as '%.10g'.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
import sys
import time
from multiprocessing import Pool

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))

from gearstudy.reference import pair as R  # noqa: E402

COLUMNS = [
    "case_id", "backlash_m", "speed_rpm", "overrides", "expected_regime",
    "expected_motion", "period", "dte_min_m", "dte_max_m", "lle_per_s",
    "impacts_drive", "impacts_back", "boundary", "margin", "transient_s",
]
PERIOD_TOL = 1e-7      # scaled Poincare repeat tolerance for period detection
CONV_TOL = 1e-9        # scaled drift required to accept a periodic row
NORMAL_MARGIN = 0.02
BOUNDARY_MARGIN = (0.005, 0.02)
CHAOS_LLE = 0.5        # 1/s: LLE above -> chaotic, |LLE| below -> quasi-periodic
NONPERIODIC_LLE_PERIODS = 400


class Refused(RuntimeError):
    pass


def fmt(x):
    if isinstance(x, bool):
        return "True" if x else "False"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, float):
        if math.isinf(x):
            return "inf"
        return "%.10g" % x
    return str(x)


def load_cases(path):
    with open(path) as fh:
        doc = yaml.safe_load(fh)
    defaults = doc.get("defaults", {})
    cases = []
    seen = set()
    for c in doc["cases"]:
        cid = c["id"]
        if cid in seen:
            raise ValueError(f"duplicate case id {cid}")
        seen.add(cid)
        over = {}
        for k, v in (c.get("overrides") or {}).items():
            if k == "mesh_damping":
                if v not in ("always", "contact"):
                    raise ValueError(f"case {cid}: mesh_damping must be always|contact")
                over[k] = v
            elif k in R.PAPER:
                over[k] = float(v)  # YAML 1.1 reads 1.2e7 (no exponent sign) as a string
            else:
                raise ValueError(f"case {cid}: unknown override {k}")
        cases.append({
            "id": cid,
            "backlash_m": float(c["backlash_m"]),
            "speed_rpm": float(c.get("speed_rpm", R.PAPER["speed_rpm"])),
            "overrides": over,
            "boundary": bool(c.get("boundary", False)),
            "intent": c.get("intent"),
            "transient_s": float(c.get("transient_s", defaults.get("transient_s", 4.0))),
            "window_periods": int(c.get("window_periods", defaults.get("window_periods", 64))),
            "samples_per_period": int(defaults.get("samples_per_period", 32)),
        })
    return cases


def overrides_str(over):
    parts = []
    for k in sorted(over):
        v = over[k]
        parts.append(f"{k}={v if isinstance(v, str) else fmt(float(v))}")
    return ";".join(parts)


def params_of(case):
    p = dict(R.PAPER)
    over = dict(case["overrides"])
    md = over.pop("mesh_damping", "always")
    p.update({k: float(v) for k, v in over.items()})
    p["backlash_m"] = case["backlash_m"]
    p["speed_rpm"] = case["speed_rpm"]
    return p, md


def derive(case):
    """Compute one CSV row (dict of python values) for a case; raises Refused."""
    p, md = params_of(case)
    t_tr = case["transient_s"]
    if t_tr < 4.0:
        raise Refused(f"{case['id']}: transient_s must be >= 4 s")
    n_win = case["window_periods"]
    T = R.mesh_period_s(p)
    t_tr = math.ceil(t_tr / T - 1e-9) * T  # whole mesh periods, never below the request
    for attempt in range(3):
        r = R.reference_run(p, t_tr, n_win, case["samples_per_period"], mesh_damping=md)
        k = R.reference_period(r.poincare, PERIOD_TOL, scale=r.state_scale)
        if k is not None and R.poincare_drift(r.poincare, k, scale=r.state_scale) <= CONV_TOL:
            break
        if k is None:
            # maybe non-periodic: decide with the Lyapunov exponent below
            le = R.reference_lle(p, r.x_end, r.t_end, NONPERIODIC_LLE_PERIODS, mesh_damping=md)
            if le.lle_per_s > -CHAOS_LLE:
                break
        t_tr = 2 * round(t_tr / T) * T
    else:
        raise Refused(f"{case['id']}: not converged after a {t_tr / 2:g} s transient")

    if k is not None:
        fl = R.reference_floquet(p, r.x_end, r.t_end, k, mesh_damping=md)
        if fl.closure > 1e-6:
            raise Refused(f"{case['id']}: period-{k} orbit does not close ({fl.closure:.2e})")
        if abs(fl.multipliers[0]) >= 1.0:
            raise Refused(f"{case['id']}: period-{k} orbit is not stable (|mu|={abs(fl.multipliers[0])})")
        lle = fl.lle_per_s
        motion = f"period-{k}"
        n_count = (n_win // k) * k
    else:
        lle = le.lle_per_s
        if lle > CHAOS_LLE and le.lle_half_per_s > CHAOS_LLE:
            motion = "chaotic"
        elif abs(lle) <= CHAOS_LLE:
            motion = "quasi-periodic"
        else:
            raise Refused(f"{case['id']}: non-periodic with ambiguous LLE {lle:.3g} 1/s")
        n_count = n_win
    t_stop = r.t_s[0] + n_count * T - 0.5 * T / case["samples_per_period"]
    imp = {s: int(np.sum(r.impact_times_s[s] < t_stop)) / n_count for s in ("drive", "back")}

    margin = r.margin
    if case["boundary"]:
        if not (BOUNDARY_MARGIN[0] <= margin <= BOUNDARY_MARGIN[1]):
            raise Refused(f"{case['id']}: boundary case margin {margin:.4f} outside {BOUNDARY_MARGIN}")
    elif margin < NORMAL_MARGIN:
        raise Refused(f"{case['id']}: margin {margin:.4f} < {NORMAL_MARGIN}")
    intent = case.get("intent")
    if intent:
        want = [s.strip() for s in str(intent).split(",")]
        got = [r.regime, motion]
        if any(w not in got for w in want):
            raise Refused(f"{case['id']}: intended {want}, got {got}")
    return {
        "case_id": case["id"],
        "backlash_m": case["backlash_m"],
        "speed_rpm": case["speed_rpm"],
        "overrides": overrides_str(case["overrides"]),
        "expected_regime": r.regime,
        "expected_motion": motion,
        "period": "" if k is None else k,
        "dte_min_m": r.dte_min_m,
        "dte_max_m": r.dte_max_m,
        "lle_per_s": float(lle),
        "impacts_drive": float(imp["drive"]),
        "impacts_back": float(imp["back"]),
        "boundary": case["boundary"],
        "margin": float(margin),
        "transient_s": float(r.transient_s),
    }


def _derive_safe(case):
    t0 = time.time()
    try:
        return case["id"], derive(case), None, time.time() - t0
    except Refused as e:
        return case["id"], None, str(e), time.time() - t0


def _cost(case):
    # rough cost estimate: mesh periods to integrate (longest jobs first keeps both
    # processes busy until the end); results are returned in cases.yaml order
    return case["speed_rpm"] * case["transient_s"] + 30.0 * case["window_periods"]


def run_all(cases, jobs):
    order = sorted(range(len(cases)), key=lambda i: (-_cost(cases[i]), i))
    if jobs > 1:
        with Pool(jobs) as pool:
            res = list(pool.imap(_derive_safe, [cases[i] for i in order], chunksize=1))
    else:
        res = [_derive_safe(cases[i]) for i in order]
    out = [None] * len(cases)
    for i, r in zip(order, res):
        out[i] = r
    return out


def to_csv(rows):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for row in rows:
        w.writerow([fmt(row[c]) for c in COLUMNS])
    return buf.getvalue()


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def compare(old, new):
    """List of mismatch messages between a CSV row (strings) and a derived row."""
    msgs = []
    for c in ("expected_regime", "expected_motion", "period", "overrides", "boundary",
              "impacts_drive", "impacts_back"):
        if old[c] != fmt(new[c]):
            msgs.append(f"{c}: csv {old[c]!r} vs derived {fmt(new[c])!r}")
    rng = new["dte_max_m"] - new["dte_min_m"]
    for c in ("dte_min_m", "dte_max_m"):
        if abs(float(old[c]) - new[c]) > 1e-7 * rng:
            msgs.append(f"{c}: csv {old[c]} vs derived {new[c]:.10g}")
    if abs(float(old["margin"]) - new["margin"]) > 1e-6:
        msgs.append(f"margin: csv {old['margin']} vs derived {new['margin']:.10g}")
    tol = 1e-6 if new["period"] != "" else 0.5
    if abs(float(old["lle_per_s"]) - new["lle_per_s"]) > tol * max(1.0, abs(new["lle_per_s"])):
        msgs.append(f"lle_per_s: csv {old['lle_per_s']} vs derived {new['lle_per_s']:.10g}")
    return msgs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default=os.path.join(HERE, "cases.yaml"))
    ap.add_argument("--csv", default=os.path.join(HERE, "regimes.csv"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--check", type=int, metavar="N", default=None,
                    help="re-derive N rows (evenly spread, boundary rows included) and compare with the CSV")
    ap.add_argument("--only", nargs="*", default=None, help="case ids to derive (prints, writes nothing)")
    ap.add_argument("--print", action="store_true", help="print the rows instead of writing")
    a = ap.parse_args(argv)

    t0 = time.time()
    cases = load_cases(a.cases)
    if a.only:
        cases = [c for c in cases if c["id"] in set(a.only)]
        a.print = True

    if a.check is not None:
        rows = read_csv(a.csv)
        by_id = {row["case_id"]: row for row in rows}
        ids = [c["id"] for c in cases]
        if set(ids) != set(by_id) or ids != [row["case_id"] for row in rows]:
            print("CSV case ids/order differ from cases.yaml: regenerate", file=sys.stderr)
            return 1
        n = max(1, min(a.check, len(cases)))
        idx = sorted(set(int(round(i)) for i in np.linspace(0, len(cases) - 1, n)))
        sample = [cases[i] for i in idx]
        results = run_all(sample, a.jobs)
        bad = 0
        for cid, new, err, dt in results:
            if err:
                print(f"FAIL {cid}: {err}")
                bad += 1
                continue
            msgs = compare(by_id[cid], new)
            print(("FAIL " if msgs else "ok   ") + f"{cid} ({dt:.1f} s)" + ("".join("\n     " + m for m in msgs)))
            bad += bool(msgs)
        print(f"checked {len(sample)} rows, {bad} mismatching, {time.time() - t0:.1f} s")
        return 1 if bad else 0

    results = run_all(cases, a.jobs)
    errors = [(cid, err) for cid, _, err, _ in results if err]
    for cid, row, err, dt in results:
        print(f"{'REFUSED' if err else 'ok':7s} {cid:34s} {dt:6.1f} s  " +
              (err if err else f"{row['expected_regime']:12s} {row['expected_motion']:10s} margin={row['margin']:.4f}"),
              file=sys.stderr)
    if errors:
        print(f"{len(errors)} case(s) refused; nothing written", file=sys.stderr)
        return 2
    text = to_csv([row for _, row, _, _ in results])
    if a.print:
        sys.stdout.write(text)
    else:
        with open(a.csv, "w", newline="") as fh:
            fh.write(text)
        print(f"wrote {a.csv} ({len(results)} rows) in {time.time() - t0:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

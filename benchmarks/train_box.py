"""Robustness over the seeded box of physical gear trains (issue 35): how many get no answer.

    python benchmarks/train_box.py [--trains 120] [--seed 35] [--jobs 2] [--only 60 119]

The box of :mod:`gearstudy.gearbox.train_box` (two and three stages, idlers, compliant shafts,
planetary stages with 3–5 planets, contact-only damping, stiffness waves, reversed loads). A train
is answered when ``simulate`` returns status ``ok``. Prints a line per train as it finishes (some take
minutes) and a summary line ``train_box_unanswered=N (x %)`` with the motions found and the time per
train.
"""
from __future__ import annotations

import argparse
import collections
import concurrent.futures
import time

import numpy as np

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.train_box import sample_train_box


def _run(args: tuple[int, int, int]) -> tuple[int, str, str, str, float]:
    i, n, seed = args
    train = sample_train_box(n, seed)[i]
    t0 = time.perf_counter()
    res = simulate(train)
    kind = "planetary" if train.stages else "parallel"
    what = f"{kind}, {len(train.meshes)} meshes, mesh_damping {train.mesh_damping}"
    return i, what, res.status, res.motion if res.status == "ok" else res.message, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trains", type=int, default=120)
    ap.add_argument("--seed", type=int, default=35)
    ap.add_argument("--jobs", type=int, default=1, help="processes (one train each at a time)")
    ap.add_argument("--only", type=int, nargs="*", help="these trains of the box only")
    args = ap.parse_args()
    which = args.only if args.only else range(args.trains)
    statuses, motions, times = collections.Counter(), collections.Counter(), []
    with concurrent.futures.ProcessPoolExecutor(args.jobs) as pool:
        jobs = [pool.submit(_run, (i, args.trains, args.seed)) for i in which]
        for job in concurrent.futures.as_completed(jobs):
            i, what, status, outcome, seconds = job.result()
            statuses[status] += 1
            if status == "ok":
                motions[outcome] += 1
            times.append(seconds)
            print(f"train {i} ({what}): {status}: {outcome} ({seconds:.1f} s)", flush=True)
    t = np.array(times)
    unanswered = len(t) - statuses["ok"]
    print(f"trains={len(t)} train_box_unanswered={unanswered} ({100 * unanswered / len(t):.1f} %) "
          + " ".join(f"{k.replace(' ', '_')}={v}" for k, v in sorted(statuses.items())) + " "
          + " ".join(f"{k.replace(' ', '_')}={v}" for k, v in sorted(motions.items()))
          + f" median_s={np.median(t):.2f} p90_s={np.percentile(t, 90):.1f} max_s={t.max():.1f} total_s={t.sum():.0f}")


if __name__ == "__main__":
    main()

"""Robustness over the seeded box of physical gear trains (issue 35): how many get no answer.

    python benchmarks/train_box.py [--trains 120] [--seed 35]

The box of :mod:`gearstudy.gearbox.train_box` (two and three stages, idlers, compliant shafts,
planetary stages with 3–5 planets, contact-only damping, stiffness waves, reversed loads). A train
is answered when ``simulate`` returns status ``ok``. Prints one line per unanswered train and a
summary line ``train_box_unanswered=N (x %)`` with the motions found and the time per train.
"""
from __future__ import annotations

import argparse
import collections
import time

import numpy as np

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.train_box import sample_train_box


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trains", type=int, default=120)
    ap.add_argument("--seed", type=int, default=35)
    args = ap.parse_args()
    trains = sample_train_box(args.trains, args.seed)
    statuses, motions, times = collections.Counter(), collections.Counter(), []
    for i, train in enumerate(trains):
        t0 = time.perf_counter()
        res = simulate(train)
        times.append(time.perf_counter() - t0)
        statuses[res.status] += 1
        motions[res.motion] += 1
        if res.status != "ok":
            kind = "planetary" if train.stages else "parallel"
            print(f"train {i} ({kind}, {len(train.meshes)} meshes, mesh_damping {train.mesh_damping}): "
                  f"{res.status}: {res.message}")
    t = np.array(times)
    unanswered = len(trains) - statuses["ok"]
    print(f"trains={len(trains)} train_box_unanswered={unanswered} ({100 * unanswered / len(trains):.1f} %) "
          + " ".join(f"{k.replace(' ', '_')}={v}" for k, v in sorted(statuses.items())) + " "
          + " ".join(f"{k}={v}" for k, v in sorted(motions.items()))
          + f" median_s={np.median(t):.2f} p90_s={np.percentile(t, 90):.1f} max_s={t.max():.1f} total_s={t.sum():.0f}")


if __name__ == "__main__":
    main()

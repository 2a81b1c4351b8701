"""Robustness over the physical parameter box of issue 11: status counts and time per case.

    python benchmarks/box.py [--cases 300] [--seed 1]

Damping 0.05–2× the paper's on ct1, ct2 and cm together (log-uniform), 60–3000 rpm,
b = 0–120 µm, e_r = 10–80 µm, k_m = 3–9·10⁶ N/m.  Prints one line per unclassified case
and a summary line.
"""
from __future__ import annotations

import argparse
import collections
import time

import numpy as np

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.params import sample_physical_box


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    pairs = sample_physical_box(args.cases, args.seed)
    simulate(pairs[0])  # compile / load the kernel
    counts, methods, times = collections.Counter(), collections.Counter(), []
    for i, pair in enumerate(pairs):
        t0 = time.perf_counter()
        res = simulate(pair)
        times.append(time.perf_counter() - t0)
        counts[res.status] += 1
        methods[res.method or res.motion] += 1
        if res.status != "ok":
            print(f"case {i}: {res.status}: {res.message} ({pair.speed_rpm:.0f} rpm, b={pair.backlash_m:.3g}, "
                  f"cm={pair.cm:.3g}, er={pair.er:.3g}, km={pair.km:.3g})")
    t = np.array(times) * 1e3
    print(f"cases={len(pairs)} " + " ".join(f"{k.replace(' ', '_')}={v}" for k, v in sorted(counts.items()))
          + " " + " ".join(f"{k}={v}" for k, v in sorted(methods.items()))
          + f" median_ms={np.median(t):.2f} p90_ms={np.percentile(t, 90):.1f} max_ms={t.max():.0f}")


if __name__ == "__main__":
    main()

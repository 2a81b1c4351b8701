"""Benchmark of the envelope study (issue 21): 10 000 tolerance samples of the pair, and one
10-minute turbulent run of the pair; then, side by side in the same run, the two-stage train
(config/two_stage.yaml): tolerance samples one by one and a 60-s turbulent run, and a 20-s turbulent
run of the NREL 5-MW drivetrain (config/wind_turbine.yaml, 13 meshes, knots a whole number of steps
apart). Measures and prints; asserts nothing.

Run:  python benchmarks/envelope.py [--samples 10000] [--workers 2] [--skip-tolerances] [--train-samples 64]

The pair's tolerance samples are split over ``--workers`` processes (as the pipeline's chunks are;
the issue's target is for 2 cores); the wall time includes starting them.
Last line (machine-readable): ``tolerance_samples=<n> tolerance_s=<s> turbulent_600s_run_s=<s>
train_tolerance_ms=<ms per sample> train_turbulent_60s_run_s=<s> wind_turbine_turbulent_20s_run_s=<s>``
"""
from __future__ import annotations

import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import yaml  # noqa: E402

from gearstudy.loads import tolerances as T  # noqa: E402
from gearstudy.stages import envelope as es  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def _config():
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg.update(yaml.safe_load((REPO / "config" / "envelope.yaml").read_text()))
    return cfg


def _evaluate(x):
    """One worker's share of the tolerance samples (its own model: a process of its own)."""
    return T.evaluate(es.tolerance_model(_config()), x)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=10000)
    ap.add_argument("--skip-tolerances", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--train-samples", type=int, default=64)
    args = ap.parse_args()
    cfg = _config()
    cfg["turbulence"] = {**cfg["turbulence"], "duration_s": 600.0}
    es.simulate_bin(cfg, es.bin_table(cfg).iloc[4].to_dict())  # numba cache warm
    spec = es._spec(cfg)
    x = T.samples(spec, T.sobol_size(args.samples), 1)
    x = {k: v[:args.samples] for k, v in x.items()}
    t0 = time.perf_counter()
    if not args.skip_tolerances:
        w = max(1, args.workers)
        parts = [{k: v[i::w] for k, v in x.items()} for i in range(w)]
        if w == 1:
            _evaluate(parts[0])
        else:
            import multiprocessing as mp
            with mp.get_context("spawn").Pool(w) as pool:
                pool.map(_evaluate, parts)
    tol_s = time.perf_counter() - t0
    print(f"{args.samples} tolerance samples on {args.workers} process(es): {tol_s:.2f} s "
          f"({1e3 * tol_s / args.samples:.2f} ms each; issue target <= 30 s on 2 cores)")
    row = es.bin_table(cfg).iloc[8].to_dict()   # 11 m/s, near rated
    t0 = time.perf_counter()
    out = es.turbulent_bin(cfg, row)
    tur_s = time.perf_counter() - t0
    print(f"10-min turbulent run at {row['wind_m_s']:g} m/s (exact piecewise-linear torque): {tur_s:.2f} s (issue target <= 10 s); "
          f"back fraction {out[0]['fraction_back']:.3g}, impacts/s back {out[0]['impacts_per_s_back']:.3g}")
    train_ms, train_tur_s = _train(args.train_samples)
    wt_s = _wind_turbine()
    print(f"tolerance_samples={args.samples} tolerance_s={tol_s:.3f} turbulent_600s_run_s={tur_s:.3f} "
          f"train_tolerance_ms={train_ms:.2f} train_turbulent_60s_run_s={train_tur_s:.3f} "
          f"wind_turbine_turbulent_20s_run_s={wt_s:.3f}")


def _train(n: int) -> tuple[float, float]:
    """The two-stage train at the 8 m/s point of a 124:1 envelope: ms per tolerance sample (one
    process), seconds for a 60-s turbulent run."""
    from gearstudy.config import study as C

    cfg = C.load_config(REPO / "config" / "two_stage.yaml")
    cfg["train"] = str(REPO / cfg["train"])
    cfg["envelope"] = {"speed_ratio": 124.0, "torque_at_rated_N_m": 100.0}
    cfg["turbulence"] = {"duration_s": 60.0, "wind_m_s": [8.0], "seed": 3}
    cfg["tolerances"] = {"wind_m_s": 8.0, "samples": n, "parameters": {
        "stage2.backlash_m": {"dist": "uniform", "low": 1.0e-5, "high": 8.0e-5},
        "stage1.er": {"dist": "uniform", "low": 2.0e-5, "high": 4.0e-5}}}
    C.validate(cfg, REPO / "workflow" / "schemas" / "train.schema.yaml")
    cfg["train_spec"] = C.read_train_file(cfg["train"])
    x = {k: v[:n] for k, v in T.samples(es._spec(cfg), T.sobol_size(n), 1).items()}
    model = es.tolerance_model(cfg)
    model({k: v[0] for k, v in x.items()})  # its tables and caches warm
    t0 = time.perf_counter()
    T.evaluate(model, x)
    ms = 1e3 * (time.perf_counter() - t0) / n
    table = es.bin_table(cfg)
    row = table[table["wind_m_s"] == 8.0].iloc[0].to_dict()
    t0 = time.perf_counter()
    out = es.turbulent_bin(cfg, row)
    tur_s = time.perf_counter() - t0
    fractions = ", ".join(f"{r['mesh']} {r['fraction_back']:.3g}" for r in out)
    print(f"two-stage train: {n} tolerance samples, {ms:.1f} ms each (one process); 60-s turbulent run at 8 m/s: "
          f"{tur_s:.2f} s; back-contact fractions {fractions}")
    return ms, tur_s


def _wind_turbine(duration_s: float = 20.0) -> float:
    """Seconds for a turbulent run of the NREL 5-MW drivetrain at 6 m/s (class B), its start state
    (the long-window steady state at the first knot's torque) included, as the pipeline's job has it."""
    from gearstudy.config import study as C

    cfg = C.load_config(REPO / "config" / "wind_turbine.yaml")
    cfg["train"] = str(REPO / cfg["train"])
    cfg["turbulence"] = {"duration_s": duration_s, "wind_m_s": [6.0], "seed": 3, "turbulence_class": "B"}
    C.validate(cfg, REPO / "workflow" / "schemas" / "train.schema.yaml")
    cfg["train_spec"] = C.read_train_file(cfg["train"])
    table = es.bin_table(cfg)
    row = table[table["wind_m_s"] == 6.0].iloc[0].to_dict()
    es.turbulent_bin({**cfg, "turbulence": {**cfg["turbulence"], "duration_s": 1.0}}, row)  # its compiled code warm
    t0 = time.perf_counter()
    out = es.turbulent_bin(cfg, row)
    wt_s = time.perf_counter() - t0
    worst = max(out, key=lambda r: r["fraction_free"])
    print(f"NREL 5-MW drivetrain: {duration_s:g}-s turbulent run at 6 m/s: {wt_s:.2f} s ({wt_s / duration_s:.2f} s per "
          f"simulated s); most free: {worst['mesh']} {worst['fraction_free']:.3g} of the time")
    return wt_s


if __name__ == "__main__":
    main()

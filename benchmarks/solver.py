"""Benchmark: gearstudy.simulate against scipy solve_ivp, Lyapunov cost, sweep cost.

Run:  /work/venv/bin/python benchmarks/solver.py [--quick] [--backlash 2e-5] [--speed-rpm 1500]

What is measured
----------------
1. gearstudy: ``simulate(GearPair(backlash_m=b, speed_rpm=n))`` with default options: the
   time to the answer (short transient, Newton shooting, steady window, regime, Floquet
   multipliers and the Lyapunov spectrum), single core (NUMBA_NUM_THREADS=1), numba cache
   warmed by one call first.
2. The answer's accuracy: gearstudy's window is the periodic orbit itself.  A response
   integrated from rest is within e^{-λt} of it, so the reference and scipy integrate
   from the static equilibrium for ``t_settle`` = the time at which that residue is below
   1e-14 of the DTE range (from gearstudy's transient_s and LLE), then over the same
   window: that is the time scipy needs to reach the same steady state.
3. scipy: one ``solve_ivp`` call per run with the plain (non-smooth) right-hand side of
   eq. (6) written the obvious scalar way, ``max_step = T/4`` (T mesh period),
   ``t_eval`` = the window samples and a non-terminal event on d(delta)/dt = 0 so the DTE
   extremes are located (not just sampled).  atol = rtol * [1e-5, 1e-5, 1e-2, 1e-2].
   For each method rtol is scanned from 1e-4 downwards; the loosest rtol whose
   DTE-extreme error is <= gearstudy's is selected, otherwise the most accurate run.
4. Errors are relative to the reference DTE range (max - min over the window):
   "ext" = max(|min - min_ref|, |max - max_ref|), "samp" = max |dte - dte_ref| over the
   window samples.  Reference: gearstudy/reference.py ``reference_run`` (independent,
   region-by-region DOP853 with located switching events), at rtol = 3e-14 by default;
   in the full run also at 1e-13, the difference printed as the reference's resolution.
5. Lyapunov: time of ``simulate`` per figure case and |LLE - Floquet exponent| / |Floquet|.
6. Continuation sweep over backlash_m (200 values x 2 directions in the full run).
7. Per case: the median wall time of ``simulate`` (config solver options, all outputs)
   over a fixed sample of 100 cases of the default study's grid and speed sweep.
8. Train: the two-stage train of config/trains/two_stage.yaml at 1500 rpm (T0 = 98 stage-1
   mesh periods): the median wall time of one ``gearstudy case --train FILE --json`` run
   in-process (``gearstudy.cli.main``, stdout captured: the file read, simulate with the CLI's
   default options, the summary, natural frequencies, Poincaré points, the sanity panel, the
   JSON text), numba and Python caches warm.  Side by side, scipy: gearstudy.reference.train
   (``solve_ivp`` DOP853 per contact state with located contact events: about as fast here as
   plain solve_ivp on the non-smooth right-hand side, and its error is controlled) from rest (the static
   equilibrium) to the first whole fundamental period after gearstudy's ``transient_s`` (when
   the response from rest is within the orbit's settling tolerance rtol·max(e_r, b)), then one
   T0 with the extremes located.  Its rtol is scanned from 1e-8 down; the loosest whose
   DTE-extreme error (per mesh, against gearstudy's, relative to that mesh's range) is within
   the orbit's accuracy (max of that tolerance over the range and gearstudy's own error against
   the reference from the same state) with equal regimes and impacts is selected, else the most
   accurate.  For scale, plain ``solve_ivp`` DOP853 on the train's equations written here
   (M q'' + C q' + K q + Σ c_j F_j = T, a sign test for the dead zone, events on dδ_j/dt = 0) is
   run over 2 T0 at rtol 1e-8 and its full-interval time extrapolated (not selected).
   --quick: the reference from rest over 2 of the fundamental periods only, its time
   extrapolated to the full interval (said so in the output); no accuracy check, no plain run.

The machine may be shared: timings are best (and median) of several repeats, and the
gearstudy / scipy runs are interleaved so that ratios are measured side by side.
The last printed line is machine-readable:
``speedup_vs_scipy=<ratio> dte_error_gearstudy=<err> dte_error_scipy=<err> per_case_ms_median=<ms>
train_case_ms_median=<ms> train_scipy_ratio=<ratio> train_limit_ratio=<ratio> compile_s=<s> compile_1proc_s=<s>
pair_case_ms_median=<ms> planetary_case_ms_median=<ms> wind_turbine_case_ms_median=<ms>
pair_turbulent_600s_s=<s> pair_limit_ratio=<ratio> wind_turbine_turbulent_s_per_s=<s>
wind_turbine_limit_ratio=<ratio> dlc12_pair_s=<s> dlc12_wind_turbine_s=<s>``
(compile_s = the cold start of a run: ``gearstudy warm --no-ramp``, the pipeline's first job, on an
empty numba cache (``NUMBA_CACHE_DIR`` a new temporary directory), wall seconds: a helper process
on the second core compiles the loop's helpers and the tables' builders while the main one compiles
the Newton step and the propagation loop (``gearstudy.warm``);
compile_1proc_s = the same compile in one process: import and first default case minus the same case warm;
ratio = selected scipy run time / time of simulate, both reaching the same steady state at
the stated accuracy; errors = "ext"; train_scipy_ratio = the train's scipy run time / median
train case time).  ``--train-only`` runs parts 8–10 alone; its last line has their keys.
9. Per case side by side: the pair, a three-planet stage, the NREL 5-MW drivetrain (medians).
10. Turbulent runs as the envelope study runs them, one core: the pair's 10 minutes at 11 m/s and
   the 5-MW's 20 s at 6 m/s (the run's own wall time after its steady start).  For these and the
   two-stage orbit (``kernel.propagate`` over 5 T0) the limit ratio: the time per sample step over
   the fast step's arithmetic (3 nx² + nx (4 H + 3) + 4 M nx flops: nx states, H harmonics, M
   meshes) at this core's rate, measured on the same product at the same size.
"""
from __future__ import annotations

import os

os.environ["NUMBA_NUM_THREADS"] = "1"
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import math  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import timeit  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from gearstudy.analysis.bifurcation import sweep  # noqa: E402
from gearstudy.dynamics.solver import simulate  # noqa: E402
from gearstudy.gearbox import model  # noqa: E402
from gearstudy.gearbox.apply import apply_param  # noqa: E402
from gearstudy.gearbox.params import GearPair  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
STATE_SCALE = np.array([1e-5, 1e-5, 1e-2, 1e-2])
FIGURE_BACKLASH = (("Fig. 2", 2.0e-5), ("Fig. 3", 3.2e-5), ("Fig. 4", 8.8e-5))


def load_reference():
    """The independent event-located DOP853 integrator (shares no code with the kernel)."""
    from gearstudy.reference import pair as reference

    return reference


def best_median(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times), out


# ----------------------------------------------------------------------------- scipy side
def make_rhs(pair: GearPair):
    """Eq. (6) written the obvious way: scalars, math.sin, one array per call."""
    I1, I2, rb1, rb2 = pair.I1, pair.I2, pair.rb1, pair.rb2
    kt1, kt2, ct1, ct2, cm, km = pair.kt1, pair.kt2, pair.ct1, pair.ct2, pair.cm, pair.km
    em, er, T1, T2, phi, b = pair.em, pair.er, pair.T1, pair.T2, pair.phi, pair.backlash_m
    w = pair.omega_rad_s
    contact_only = pair.mesh_damping == "contact"

    def rhs(t, x):
        s = w * t + phi
        d = rb1 * x[0] - rb2 * x[1] - em - er * math.sin(s)
        dd = rb1 * x[2] - rb2 * x[3] - er * w * math.cos(s)
        if d > b:
            f = d - b
        elif d < -b:
            f = d + b
        else:
            f = 0.0
        F = km * f + (0.0 if (contact_only and f == 0.0) else cm) * dd
        return np.array([x[2], x[3], (T1 - ct1 * x[2] - kt1 * x[0] - rb1 * F) / I1,
                         (-T2 - ct2 * x[3] - kt2 * x[1] + rb2 * F) / I2])

    def ddelta(t, x):
        return rb1 * x[2] - rb2 * x[3] - er * w * math.cos(w * t + phi)

    return rhs, ddelta


def dte_of(pair, t, X):
    return pair.rb1 * X[..., 0] - pair.rb2 * X[..., 1] - pair.em - pair.er * np.sin(
        pair.omega_rad_s * t + pair.phi)


def scipy_run(pair, method, rtol, t_eval, t_window0, max_step):
    """Integrate from rest; t_eval: the window samples (from t_window0 on)."""
    rhs, ddelta = make_rhs(pair)
    x0 = model.static_equilibrium(pair)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sol = solve_ivp(rhs, (0.0, float(t_eval[-1])), x0, method=method, rtol=rtol,
                        atol=rtol * STATE_SCALE, max_step=max_step, t_eval=t_eval, events=ddelta)
    if sol.status != 0 or sol.y.shape[1] != len(t_eval):
        raise RuntimeError(f"solve_ivp {method} rtol={rtol:g}: {sol.message}")
    dte = dte_of(pair, t_eval, sol.y.T)
    te, ye = sol.t_events[0], sol.y_events[0]
    keep = te >= t_window0
    extrema = np.concatenate([dte_of(pair, te[keep], ye[keep]), dte])
    return dte, float(extrema.min()), float(extrema.max()), sol.nfev


# ----------------------------------------------------------------------------- errors
class Reference:
    """Reference DTE at gearstudy's window sample times, and the exact window extremes."""

    def __init__(self, R, pair, res, rtol, t_settle):
        q = {k: getattr(pair, k) for k in R.PAPER}
        N = res.samples_per_section
        W = len(res.t_s) // N
        t0 = time.perf_counter()
        ref = R.reference_run(q, t_settle, W, N, mesh_damping=pair.mesh_damping,
                              rtol=rtol, atol=rtol * R.STATE_SCALE)
        self.seconds = time.perf_counter() - t0
        self.nfev, self.rtol = ref.nfev, rtol
        self.t_s = ref.t_s
        # both windows start at a whole number of mesh periods: same phases
        h = pair.mesh_period_s / N
        if len(ref.t_s) != len(res.t_s) or np.max(np.abs(np.mod(ref.t_s - res.t_s + 0.5 * h, pair.mesh_period_s)
                                                          - 0.5 * h)) > 1e-6 * h:
            raise RuntimeError("reference and gearstudy sample phases do not line up")
        self.dte = ref.dte_m
        self.dmin, self.dmax = ref.dte_min_m, ref.dte_max_m
        self.range = ref.dte_max_m - ref.dte_min_m
        self.regime = ref.regime

    def errors(self, dte, dmin, dmax):
        ext = max(abs(dmin - self.dmin), abs(dmax - self.dmax)) / self.range
        samp = float(np.max(np.abs(dte - self.dte))) / self.range
        return ext, samp


# ----------------------------------------------------------------------------- main
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--backlash", type=float, default=2.0e-5, help="backlash_m (default 2e-5)")
    ap.add_argument("--speed-rpm", type=float, default=1500.0, help="input speed (default 1500)")
    ap.add_argument("--quick", action="store_true", help="~1 minute version")
    ap.add_argument("--repeats", type=int, default=None,
                    help="extra timed runs of each selected scipy run (default 3, quick 1); "
                         "gearstudy is timed 5 times per round")
    ap.add_argument("--max-step-frac", type=float, default=4.0, help="scipy max_step = T / this")
    ap.add_argument("--ref-rtol", type=float, default=3e-14, help="reference rtol (default 3e-14)")
    ap.add_argument("--max-run-s", type=float, default=60.0,
                    help="stop tightening a scipy method once one run takes longer than this")
    ap.add_argument("--train-only", action="store_true", help="only the trains: parts 8-10")
    a = ap.parse_args(argv)
    quick = a.quick
    if a.train_only:
        t_start = time.perf_counter()
        train = train_benchmark(quick, a.repeats or (1 if quick else 3))
        cases = planetary_benchmark(3 if quick else 5)
        turbulent = turbulent_benchmark(quick)
        print(f"\ntotal benchmark wall time {time.perf_counter() - t_start:.1f} s")
        print(train_keys(train) + f" compile_s={cold_warm_s():.3g} compile_1proc_s={cold_compile_s():.3g} "
              + " ".join(f"{k}={v:.4g}" for k, v in {**cases, **turbulent}.items()))
        return
    reps = a.repeats or (1 if quick else 3)
    gs_reps = 5
    rtols = [1e-4, 1e-8, 1e-12] if quick else [10.0 ** -k for k in range(4, 14)]
    sweep_n = 20 if quick else 200
    t_start = time.perf_counter()

    pair = GearPair(backlash_m=a.backlash, speed_rpm=a.speed_rpm)
    T = pair.mesh_period_s
    print(f"gearstudy solver benchmark ({'quick' if quick else 'full'}); NUMBA_NUM_THREADS="
          f"{os.environ['NUMBA_NUM_THREADS']}, rounds={reps} (gearstudy x{gs_reps} per round), "
          f"cpus={os.cpu_count()}")
    print(f"case: paper parameters, backlash_m={pair.backlash_m:g} m, speed_rpm={pair.speed_rpm:g} "
          f"(mesh {pair.mesh_hz:g} Hz, T={T:.6g} s)")

    # --- gearstudy (warm the numba cache first)
    simulate(pair)
    res = simulate(pair)
    if res.status != "ok":
        print(f"WARNING: simulate status {res.status!r}: {res.message}")
    N = res.samples_per_section
    W = len(res.t_s) // N
    span_m = res.dte_max_m - res.dte_min_m
    tol_m = 1e-8 * max(pair.er, pair.backlash_m, 1e-6)  # the settling criterion of transient_s
    # from rest, the residue is tol at transient_s and decays at the LLE: below 1e-14 of the range at
    t_settle = res.transient_s + math.log(tol_m / (1e-14 * span_m)) / abs(res.lle_per_s)
    n_settle = int(math.ceil(t_settle / T))
    t_eval = n_settle * T + (res.t_s - res.t_s[0])
    t_end = float(t_eval[-1])
    print(f"gearstudy: status={res.status} method={res.method} regime={res.regime} motion={res.motion} "
          f"transient={res.transient_s:.6g} s (predicted), window {W} periods x {N} samples")
    print(f"from rest, the response is within 1e-14 of the DTE range after {n_settle * T:.4g} s: the "
          f"reference and scipy integrate [0, {t_end:.6g}] s ({t_end / T:.0f} mesh periods)")

    # --- reference
    R = load_reference()
    if R is None:
        raise SystemExit("gearstudy/reference.py with reference_run is required")
    ref = Reference(R, pair, res, a.ref_rtol, n_settle * T)
    print(f"reference: gearstudy/reference.py reference_run rtol={ref.rtol:g}, {ref.seconds:.1f} s, "
          f"nfev={ref.nfev}, regime={ref.regime}, DTE [{ref.dmin:.6e}, {ref.dmax:.6e}] m, "
          f"range {ref.range:.4e} m")
    r_ext = r_samp = None
    if not quick:
        ref2 = Reference(R, pair, res, 1e-13, n_settle * T)
        r_ext, r_samp = ref.errors(ref2.dte, ref2.dmin, ref2.dmax)
        print(f"  reference resolution |ref(1e-13) - ref({ref.rtol:g})|: ext={r_ext:.2e} "
              f"samp={r_samp:.2e} (errors below this are not resolved)")
    gs_ext, gs_samp = ref.errors(res.dte_m, res.dte_min_m, res.dte_max_m)
    print(f"gearstudy error vs reference: ext={gs_ext:.2e} samp={gs_samp:.2e}")
    if r_ext is not None and gs_ext <= r_ext:
        print("  note: gearstudy's ext error is below the reference's resolution, so it is an "
              "upper bound at the noise floor, and 'equal accuracy' at that level is not resolved")

    # --- scipy scan
    max_step = T / a.max_step_frac
    print(f"\nscipy solve_ivp scan: t in [0, {t_end:.6g}] s, max_step=T/{a.max_step_frac:g}, "
          f"atol=rtol*{STATE_SCALE.tolist()}, t_eval=window samples, event d(delta)/dt=0 (1 run each)")
    rows = {}
    chosen = {}
    for method in ("LSODA", "DOP853"):
        for rtol in rtols:
            t0 = time.perf_counter()
            dte, dmin, dmax, nfev = scipy_run(pair, method, rtol, t_eval, t_eval[0], max_step)
            el = time.perf_counter() - t0
            ext, samp = ref.errors(dte, dmin, dmax)
            rows[(method, rtol)] = dict(t=el, n=1, ext=ext, samp=samp, nfev=nfev, med=el)
            meets = ext <= gs_ext
            print(f"  {method:6s} rtol={rtol:7.0e} {el:7.2f} s nfev={nfev:8d} ext={ext:.2e} "
                  f"samp={samp:.2e}{'  <= gearstudy (ext)' if meets else ''}", flush=True)
            if meets:
                chosen[method] = (rtol, True)
                break
            if el > a.max_run_s:
                print(f"  {method}: run exceeded {a.max_run_s:g} s, not tightening further")
                break
        if method not in chosen:
            best = min((k for k in rows if k[0] == method), key=lambda k: rows[k]["ext"])
            chosen[method] = (best[1], False)

    # --- side-by-side timing: gearstudy default, gearstudy steady-only, selected scipy runs
    times = {"gs": []}
    for m in chosen:
        times[m] = []
    for _ in range(reps):
        for key in times:
            for _ in range(gs_reps if key.startswith("gs") else 1):
                t0 = time.perf_counter()
                if key == "gs":
                    simulate(pair)
                else:
                    scipy_run(pair, key, chosen[key][0], t_eval, t_eval[0], max_step)
                times[key].append(time.perf_counter() - t0)
    # add the single scan run of each selected row to its repeats
    for m, (rtol, _) in chosen.items():
        row = rows[(m, rtol)]
        allt = times[m] + [row["t"]]
        row.update(t=min(allt), med=statistics.median(allt), n=len(allt))
    gs_t, gs_med = min(times["gs"]), statistics.median(times["gs"])

    # --- table
    print(f"\n{'method':28s} {'rtol':>7s} {'time[s]':>9s} {'median':>9s} {'n':>3s} "
          f"{'ext err':>9s} {'samp err':>9s} {'nfev':>8s} {'ratio':>8s}")
    print(f"{'gearstudy simulate':28s} {'-':>7s} {gs_t:9.4f} {gs_med:9.4f} {len(times['gs']):3d} "
          f"{gs_ext:9.2e} {gs_samp:9.2e} {'-':>8s} {1.0:8.1f}")
    for (m, rtol), row in rows.items():
        mark = ""
        if chosen[m][0] == rtol:
            mark = " <- selected (ext <= gearstudy)" if chosen[m][1] else " <- selected (most accurate)"
        print(f"{'scipy ' + m:28s} {rtol:7.0e} {row['t']:9.3f} {row['med']:9.3f} {row['n']:3d} "
              f"{row['ext']:9.2e} {row['samp']:9.2e} {row['nfev']:8d} {row['t'] / gs_t:8.1f}{mark}")
    print("ratio = time / gearstudy simulate time (best of repeats); 'n' = runs timed; "
          "unselected scipy rows are single runs")

    meeting = [m for m, (_, ok) in chosen.items() if ok]
    if meeting:
        sel = min(meeting, key=lambda m: rows[(m, chosen[m][0])]["t"])
        why = "fastest scipy method with ext error <= gearstudy's"
    else:
        sel = min(chosen, key=lambda m: rows[(m, chosen[m][0])]["ext"])
        why = "no scipy run reached gearstudy's ext error: most accurate scipy run"
    srow = rows[(sel, chosen[sel][0])]
    # time to the answer: scipy computes no exponents, gearstudy's time includes them
    speedup = srow["t"] / gs_t
    print(f"\nselected baseline: scipy {sel} rtol={chosen[sel][0]:g} ({why})")
    print(f"  speedup, time to the steady state (gearstudy incl. Floquet/Lyapunov): {speedup:.1f}x best, "
          f"{srow['med'] / gs_med:.1f}x median; target 5000x: {'MET' if speedup >= 5000 else 'NOT met'}")
    if srow["samp"] > gs_samp:
        print(f"  note: its sampled-DTE error {srow['samp']:.2e} is worse than gearstudy's {gs_samp:.2e}")
    # rhs cost: gearstudy.gearbox.model.rhs instead of the scalar rhs above
    f_rhs, _ = make_rhs(pair)
    x_test = model.static_equilibrium(pair)
    us_own = min(timeit.repeat(lambda: f_rhs(0.1, x_test), number=2000, repeat=3)) / 2000
    us_mod = min(timeit.repeat(lambda: model.rhs(pair, 0.1, x_test), number=2000, repeat=3)) / 2000
    print(f"  rhs cost: scalar rhs {us_own * 1e6:.2f} us/call, gearstudy.gearbox.model.rhs {us_mod * 1e6:.2f} us/call;"
          f" with model.rhs the selected run would take ~{srow['t'] + srow['nfev'] * (us_mod - us_own):.2f} s")
    fastest = min(rows.values(), key=lambda r: r["t"])
    print(f"  fastest scipy run at any accuracy: {fastest['t']:.2f} s (ext error {fastest['ext']:.1e})"
          f" = {fastest['t'] / gs_t:.1f}x gearstudy")

    # --- Lyapunov
    print("\nLyapunov: simulate() time (incl. full spectrum + Floquet) and |LLE - Floquet| / |Floquet|"
          " (target <= 1 % in <= 0.1 s)")
    cases = [("benchmark case", pair)] + [(f, GearPair(backlash_m=b, speed_rpm=a.speed_rpm))
                                          for f, b in FIGURE_BACKLASH]
    for name, p in cases:
        tb, tm, r = best_median(lambda p=p: simulate(p), gs_reps)
        if r.floquet_multipliers is not None and r.period:
            fl = math.log(abs(r.floquet_multipliers[0])) / (r.period / r.mesh_hz)
            rel = abs(r.lle_per_s - fl) / abs(fl)
            ok = rel <= 0.01 and tb <= 0.1
            print(f"  {name:14s} b={p.backlash_m:.3g} {r.regime:12s} {r.motion:9s} time {tb:.4f} s "
                  f"(median {tm:.4f}) LLE={r.lle_per_s:.6g}/s +- {r.lle_error_per_s:.2g} "
                  f"Floquet={fl:.6g}/s rel.diff={rel:.2e} -> {'ok' if ok else 'MISSED'}")
        else:
            print(f"  {name:14s} b={p.backlash_m:.3g} {r.regime:12s} {r.motion:9s} time {tb:.4f} s "
                  f"LLE={r.lle_per_s:.6g}/s +- {r.lle_error_per_s:.2g} (no Floquet: not periodic)")

    # --- continuation sweep
    values = np.linspace(0.0, 1e-4, sweep_n)
    t0 = time.perf_counter()
    df = sweep(pair, "backlash_m", values, "both")
    el = time.perf_counter() - t0
    npts = len(df)
    status = df["status"].value_counts().to_dict()
    print(f"\ncontinuation sweep backlash_m in [0, 1e-4], {sweep_n} values x 2 directions = {npts} points: "
          f"{el:.2f} s total, {el / npts * 1e3:.1f} ms/point (status {status})")
    if npts != 400:
        print(f"  (quick: a 400-point sweep would take ~{el / npts * 400:.1f} s)")

    # --- per case over the default study
    per_case = per_case_times(100 if not quick else 40)
    print(f"\nper case, {len(per_case)} cases of the default grid and speed sweep (config solver options, "
          f"all outputs): median {np.median(per_case) * 1e3:.2f} ms, p90 {np.percentile(per_case, 90) * 1e3:.2f} ms, "
          f"max {np.max(per_case) * 1e3:.1f} ms; target <= 1 ms")

    # --- the two-stage train; the planetary stage and the 5-MW drivetrain beside the pair
    train = train_benchmark(quick, reps)
    cases = planetary_benchmark(3 if quick else 5)
    turbulent = turbulent_benchmark(quick)

    compile_s, compile_1proc_s = cold_warm_s(), cold_compile_s()
    print("\nIEC DLC 1.2 sets (the issue-32 targets: the pair's <= 180 s, the 5-MW's <= 2700 s on 2 cores):")
    dlc = dlc_benchmark(quick)
    print(f"\ncold start on an empty numba cache: gearstudy warm (2 processes) {compile_s:.1f} s (target <= 20 s); "
          f"a default case in one process {compile_1proc_s:.1f} s")
    print(f"\ntotal benchmark wall time {time.perf_counter() - t_start:.1f} s")
    print(f"speedup_vs_scipy={speedup:.4g} dte_error_gearstudy={gs_ext:.3e} "
          f"dte_error_scipy={srow['ext']:.3e} per_case_ms_median={np.median(per_case) * 1e3:.3g} "
          + train_keys(train) + f" compile_s={compile_s:.3g} compile_1proc_s={compile_1proc_s:.3g} "
          + " ".join(f"{k}={v:.4g}" for k, v in {**cases, **turbulent, **dlc}.items()))


COLD_CASE = """
import time
t0 = time.perf_counter()
from gearstudy.gearbox.params import GearPair
from gearstudy.dynamics.solver import simulate
simulate(GearPair())
t1 = time.perf_counter()
simulate(GearPair())
print(2 * t1 - t0 - time.perf_counter())
"""


def cold_warm_s() -> float:
    """Wall seconds of ``gearstudy warm --no-ramp`` (the pipeline's first job) on an empty numba cache."""
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "gearstudy.warm", "--no-ramp"], env={**os.environ, "NUMBA_CACHE_DIR": cache},
                       capture_output=True, text=True, check=True)
        return time.perf_counter() - t0


def cold_compile_s() -> float:
    """Seconds a fresh process on an empty numba cache spends before its first default case
    beyond what the case itself costs warm."""
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as cache:
        out = subprocess.run([sys.executable, "-c", COLD_CASE], env={**os.environ, "NUMBA_CACHE_DIR": cache},
                             capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


# ----------------------------------------------------------------------------- the train
TRAIN_FILE = REPO / "config" / "trains" / "two_stage.yaml"
TRAIN_RPM = 1500.0


PLANETARY_ONLY = """
bodies:  {sun: {inertia: 0.05}, carrier: {inertia: 2.0}}
shafts:
  - {between: [sun, ground], k: 0.0, c: 50}
  - {between: [carrier, ground], k: 5.0e6, c: 200}
planetary:
  - name: ps1
    sun: {body: sun, z: 22, rb: 0.075}
    ring: {body: ground, z: 98, rb: 0.334091}
    carrier: {body: carrier, r: 0.217673}
    planets: {n: 3, z: 38, rb: 0.129545, inertia: 0.15, mass: 12.0}
    meshes:
      sun:  {km: 1.2e9, cm: 4.0e3, backlash_m: 5.0e-5, em: 0.0, er: 2.0e-6}
      ring: {km: 1.6e9, cm: 5.0e3, backlash_m: 5.0e-5, em: 0.0, er: 2.0e-6}
torques: {sun: 2000}
speed: {body: sun, rpm: 1500}
"""


def planetary_benchmark(repeats: int = 5) -> dict:
    """Per-case times side by side: the paper's pair, a three-planet stage alone (6 meshes; the
    stage of config/trains/planetary.yaml, carrier on a spring to ground; target ≤ 50 ms) and the
    NREL 5-MW drivetrain of config/trains/wind_turbine.yaml (13 meshes, long-window fallback, with
    the study's solver options; target ≤ 200 ms).  Medians of ``repeats`` warm runs."""
    import yaml

    from gearstudy.config.study import load_config, solver_options, study_train
    from gearstudy.gearbox.train_file import train_from_mapping

    stage = train_from_mapping(yaml.safe_load(PLANETARY_ONLY), source="planetary stage")
    cfg = load_config(REPO / "config" / "wind_turbine.yaml")
    wind, wind_opts = study_train(cfg), solver_options(cfg)
    cases = (("pair (paper)", "pair_case_ms_median", GearPair(), {}),
             ("three-planet stage (6 meshes)", "planetary_case_ms_median", stage, {}),
             ("NREL 5-MW drivetrain (13 meshes)", "wind_turbine_case_ms_median", wind, wind_opts))
    out = {}
    print("\nper-case time (median of warm runs):")
    for label, key, system, opts in cases:
        res = simulate(system, **opts)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            simulate(system, **opts)
            times.append(time.perf_counter() - t0)
        out[key] = 1e3 * float(np.median(times))
        print(f"  {label:34s} {out[key]:9.1f} ms  ({res.method or res.status}, {res.motion})")
    return out


@njit(cache=True)
def _matvec_loop(A, x, y, reps):
    """y ← A (x − y) + x, reps times: the fast step's product at its size, as the loop writes it."""
    n = x.shape[0]
    for _ in range(reps):
        for a in range(n):
            acc = x[a]
            for b in range(n):
                acc += A[a, b] * (x[b] - y[b])
            y[a] = acc
    return y


def machine_flops(nx: int) -> float:
    """This core's rate (flop/s) on the fast step's product at size nx (3 flops an entry), best of 5."""
    rng = np.random.default_rng(0)
    A = rng.standard_normal((nx, nx)) * (0.5 / nx)
    x, y = rng.standard_normal(nx), np.zeros(nx)
    reps = max(1, int(2e7 // (3 * nx * nx)))
    _matvec_loop(A, x, y, 1)
    best = min(timeit.repeat(lambda: _matvec_loop(A, x, y, reps), number=1, repeat=5))
    return 3.0 * nx * nx * reps / best


def step_flops(tab) -> int:
    """Arithmetic of one fast sample step of ``gearstudy.dynamics.kernel._run`` (no switch): the
    particular solution at the step end (4 per harmonic and state), the product Φ (x − x_p) with its
    sums (3 nx²), the drift and rate terms (3 nx), and δ, δ̇ of each mesh at the step end (4 nx)."""
    nx, M, H = tab.nx, tab.M, tab.data.harm.shape[0]
    return 3 * nx * nx + nx * (4 * H + 3) + 4 * M * nx


def limit_line(label: str, tab, seconds_per_step: float) -> float:
    """Print and return the ratio of a measured time per step to the fast step's arithmetic at this
    core's measured rate (1 = the loop runs at the speed of its own flops)."""
    flops = step_flops(tab)
    rate = machine_flops(tab.nx)
    ratio = seconds_per_step / (flops / rate)
    print(f"  {label}: {seconds_per_step * 1e9:.0f} ns a step; the fast step's {flops} flops at this core's "
          f"{rate / 1e9:.2f} Gflop/s take {flops / rate * 1e9:.0f} ns: limit ratio {ratio:.3g}")
    return ratio


def _study_config(name: str) -> dict:
    from gearstudy.config.study import load_config

    cfg = load_config(REPO / "config" / "config.yaml")
    for k, v in load_config(REPO / "config" / name).items():   # Snakemake's merge: key by key, one level down
        cfg[k] = {**cfg[k], **v} if isinstance(v, dict) and isinstance(cfg.get(k), dict) else v
    return cfg


def turbulent_benchmark(quick: bool) -> dict:
    """Issue 33's turbulent runs, one core: the pair's 10-minute run at 11 m/s (config/envelope.yaml)
    and the 5-MW's at 6 m/s (config/wind_turbine.yaml) over 20 s (quick: 60 s and 5 s, scaled), as
    the study runs them (``gearstudy.stages.envelope.turbulent_bin``: the run's own wall time, after
    its steady start); and each run's time per sample step against the arithmetic limit."""
    from gearstudy.config import envelope as ec
    from gearstudy.dynamics import kernel
    from gearstudy.stages import envelope as es

    out = {}
    print("\nturbulent runs (one core; issue-33 targets: the pair's 600 s <= 2 s, the 5-MW <= 0.05 s per simulated s):")
    for key, limit_key, name, wind, duration in (
            ("pair_turbulent_600s_s", "pair_limit_ratio", "envelope.yaml", 11.0, 60.0 if quick else 600.0),
            ("wind_turbine_turbulent_s_per_s", "wind_turbine_limit_ratio", "wind_turbine.yaml", 6.0, 5.0 if quick else 20.0)):
        cfg = _study_config(name)
        rows = ec.bin_rows(ec.envelope_section(cfg))
        row = min((r for r in rows if r["rotor_rpm"] > 0), key=lambda r: abs(r["wind_m_s"] - wind))
        for seconds in (1.0, duration):  # a short run first: the compiled driver loaded, the tables built
            cfg["turbulence"] = {**cfg["turbulence"], "duration_s": seconds}
            res = es.turbulent_bin(cfg, row)
        wall = float(res[0]["wall_s"])
        system = es.turbulent_input(cfg, row)["system"]
        n_T0 = kernel.samples_per_T0_for(model.as_system(system), es.solver_opts(cfg).samples_per_period)
        tab = kernel.build_tables(system, n_T0)
        steps = duration / tab.h
        out[key] = wall * 600.0 / duration if key.startswith("pair") else wall / duration
        print(f"  {name} at {row['wind_m_s']:g} m/s: {duration:g} s simulated in {wall:.2f} s ({res[0]['status']}; "
              f"{steps:.3g} steps of {tab.nx} states, {tab.M} meshes): {key}={out[key]:.4g}")
        out[limit_key] = limit_line("time per step", tab, wall / steps)
    return out


def dlc_benchmark(quick: bool) -> dict:
    """The IEC DLC 1.2 set's time on 2 cores, from runs measured here: the pair's (config/envelope.yaml)
    10-minute runs at 3 bins (low, rated, high wind) and the 5-MW's (config/wind_turbine.yaml) at its
    study's bins for 60 s (quick: 120 s and 10 s), each scaled to the full set: every operating bin × 6
    seeds × 600 s, over 2 cores.  One job per run, as the pipeline runs them."""
    from gearstudy.config import envelope as ec
    from gearstudy.config.study import load_config
    from gearstudy.stages import fatigue as fs

    out = {}
    for key, name, winds, duration in (("dlc12_pair_s", "envelope.yaml", [5.0, 11.0, 20.0], 120.0 if quick else 600.0),
                                       ("dlc12_wind_turbine_s", "wind_turbine.yaml", [10.0, 18.0], 10.0 if quick else 60.0)):
        cfg = load_config(REPO / "config" / "config.yaml")
        for k, v in load_config(REPO / "config" / name).items():   # Snakemake's merge: key by key, one level down
            cfg[k] = {**cfg[k], **v} if isinstance(v, dict) and isinstance(cfg.get(k), dict) else v
        cfg["fatigue"] = {**(cfg.get("fatigue") or {}), "seeds": 1, "duration_s": duration, "wind_m_s": winds}
        n_bins = len(ec.bins(ec.envelope_section(cfg)).centre_m_s)
        walls = []
        for job in range(len(ec.dlc_jobs(cfg))):
            t0 = time.perf_counter()
            rows = fs.dlc_run(cfg, job)
            walls.append(time.perf_counter() - t0)
            if rows[0]["status"] != "ok":
                print(f"  {name} run {job}: {rows[0]['status']}")
        per_600 = float(np.mean(walls)) * 600.0 / duration
        out[key] = per_600 * n_bins * 6 / 2
        print(f"  DLC 1.2 of {name}: a 600-s run {per_600:.1f} s (mean of {len(walls)} bins, {duration:g} s measured); "
              f"{n_bins} bins x 6 seeds on 2 cores: {out[key]:.0f} s")
    return out


def train_keys(train: dict) -> str:
    return (f"train_case_ms_median={train['case_ms']:.4g} train_scipy_ratio={train['ratio']:.4g} "
            f"train_limit_ratio={train['limit']:.3g}")


def cli_train_case(path, rpm) -> str:
    """`gearstudy case --train FILE --speed-rpm N --json` in-process: its JSON text."""
    import contextlib
    import io

    from gearstudy import cli

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = cli.main(["case", "--train", str(path), "--speed-rpm", f"{rpm:g}", "--json"])
    if code != 0:
        raise RuntimeError(f"gearstudy case --train exited {code}")
    return out.getvalue()


def make_train_rhs(train):
    """The train's equations written the obvious way (numpy vectors, a sign test for the dead zone):
    M q'' + C q' + K q + Σ_j c_j F_j = T, F_j = d_j δ_j' + k_j f(δ_j), δ_j = c_j·q − e_j(t)."""
    if any(m.km_var > 0 for m in train.meshes):
        raise ValueError("the benchmark's plain rhs has no stiffness wave")
    inv_m, K, C, L, T = 1.0 / train.inertia, train.stiffness, train.damping, train.lines, train.torque
    km, cm, b = (np.array([getattr(m, k) for m in train.meshes]) for k in ("km", "cm", "backlash_m"))
    em, er, phi = (np.array([getattr(m, k) for m in train.meshes]) for k in ("em", "er", "phi"))
    w = 2 * math.pi * np.asarray(train.mesh_hz, dtype=float)
    contact_only = train.mesh_damping == "contact"
    n = len(inv_m)

    def rhs(t, y):
        q, qd = y[:n], y[n:]
        ph = w * t + phi
        d = L @ q - em - er * np.sin(ph)
        dd = L @ qd - er * w * np.cos(ph)
        f = np.where(d > b, d - b, np.where(d < -b, d + b, 0.0))
        F = km * f + (cm * (f != 0.0) if contact_only else cm) * dd
        return np.concatenate([qd, inv_m * (T - K @ q - C @ qd - L.T @ F)])

    def events(j):
        def ev(t, y):
            return float(L[j] @ y[n:] - er[j] * w[j] * math.cos(w[j] * t + phi[j]))
        return ev

    def dte(t, Y):
        t = np.asarray(t, dtype=float)
        return Y[..., :n] @ L.T - em - er * np.sin(np.multiply.outer(t, w) + phi)

    return rhs, [events(j) for j in range(len(train.meshes))], dte


def scipy_train_run(train, y0, rtol, t_window0, t_eval, method="DOP853"):
    """From rest (y0 at t = 0) to the end of t_eval: DTE at t_eval and the located window extremes."""
    rhs, evs, dte_of_ = make_train_rhs(train)
    scale = np.concatenate([1e-5 / np.abs(train.lines).max(axis=0), 1e-2 / np.abs(train.lines).max(axis=0)])
    max_step = 1.0 / (4.0 * max(train.mesh_hz))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sol = solve_ivp(rhs, (0.0, float(t_eval[-1])), y0, method=method, rtol=rtol, atol=rtol * scale,
                        max_step=max_step, t_eval=t_eval, events=evs)
    if sol.status != 0 or sol.y.shape[1] != len(t_eval):
        raise RuntimeError(f"solve_ivp {method} rtol={rtol:g}: {sol.message}")
    dte = dte_of_(t_eval, sol.y.T)
    lo, hi = dte.min(axis=0), dte.max(axis=0)
    for j, (te, ye) in enumerate(zip(sol.t_events, sol.y_events)):
        keep = te >= t_window0
        if keep.any():
            d = dte_of_(te[keep], ye[keep])[:, j]
            lo[j], hi[j] = min(lo[j], d.min()), max(hi[j], d.max())
    return dte, lo, hi, sol.nfev


def train_benchmark(quick: bool, reps: int) -> dict:
    """Part 8: the two-stage train, gearstudy's CLI case against scipy from rest (see the docstring)."""
    import json

    from gearstudy.gearbox.train_file import load_train
    from gearstudy.reference import train as reference_train

    train = load_train(TRAIN_FILE).with_value("speed_rpm", TRAIN_RPM)
    T0 = train.fundamental_period_s
    print(f"\ntrain: {TRAIN_FILE.relative_to(REPO)} at {TRAIN_RPM:g} rpm, meshes "
          + ", ".join(f"{m.name} {f:.6g} Hz" for m, f in zip(train.meshes, train.mesh_hz))
          + f", T0 = {T0:.6g} s = {train.harmonics[0]} {train.meshes[0].name} mesh periods")
    # gearstudy: the CLI case in-process (warm first), and simulate alone for its numbers
    cli_train_case(TRAIN_FILE, TRAIN_RPM)
    case_reps = 5 if quick else 20
    res = simulate(train)
    if res.status != "ok" or not res.period:
        raise RuntimeError(f"train: simulate gave {res.status} {res.motion}: {res.message}")
    summary = json.loads(cli_train_case(TRAIN_FILE, TRAIN_RPM))
    assert [m["regime"] for m in summary["meshes"]] == [m.regime for m in res.meshes]
    N = res.samples_per_section
    span = np.array([m.dte_max_m - m.dte_min_m for m in res.meshes])
    lo_gs = np.array([m.dte_min_m for m in res.meshes])
    hi_gs = np.array([m.dte_max_m for m in res.meshes])
    tol_m = 1e-8 * max(max(m.er for m in train.meshes), max(m.backlash_m for m in train.meshes), 1e-6)
    print(f"gearstudy: {res.motion} ({res.method}), " + ", ".join(f"{m.name} {m.regime}" for m in res.meshes)
          + f"; transient from rest {res.transient_s:.4g} s (predicted), LLE {res.lle_per_s:.4g} 1/s")

    # gearstudy's own accuracy: the reference from the window's first state over one T0
    if quick:
        gs_err = math.nan
        print("gearstudy error vs gearstudy.reference.train: skipped (--quick)")
    else:
        t0 = time.perf_counter()
        y_start = np.concatenate([res.angles_rad[0], res.rates_rad_s[0]])
        ref = reference_train.run(train.as_dict(), y0=y_start, t0=float(res.t_s[0]), transient_periods=0,
                                  window_periods=res.period)
        gs_err = float(np.max(np.maximum(np.abs(ref.dte_min - lo_gs), np.abs(ref.dte_max - hi_gs)) / span))
        print(f"gearstudy error vs gearstudy.reference.train (same start state, {res.period} T0, "
              f"{time.perf_counter() - t0:.1f} s): ext={gs_err:.2e}")
    target = max(float(np.max(tol_m / span)), 0.0 if math.isnan(gs_err) else gs_err)

    # scipy from rest over the transient, then one fundamental period
    n_settle = int(math.ceil(res.transient_s / T0))
    y_rest = model.static_equilibrium(train)
    spec = train.as_dict()

    def reference_from_rest(rtol, periods=n_settle):
        ref = reference_train.run(spec, transient_periods=periods, window_periods=1, rtol=rtol)
        ext = float(np.max(np.maximum(np.abs(ref.dte_min - lo_gs), np.abs(ref.dte_max - hi_gs)) / span))
        same = ref.regimes == [m.regime for m in res.meshes] and np.array_equal(
            ref.impacts_drive, [m.impacts_per_period["drive"] for m in res.meshes])
        return ext, same

    if quick:
        short = 2
        t0 = time.perf_counter()
        reference_from_rest(1e-8, short - 1)
        el = time.perf_counter() - t0
        scipy_row = dict(rtol=1e-8, t=el * (n_settle + 1) / short, ext=math.nan, met=False)
        print(f"scipy (gearstudy.reference.train: solve_ivp DOP853, event-located) from rest, rtol=1e-8: --quick: "
              f"shortened to {short} of {n_settle + 1} T0 ({el:.2f} s), the full-interval time extrapolated to "
              f"{scipy_row['t']:.2f} s; accuracy not measured; plain solve_ivp skipped")
        times = [scipy_row["t"]]
    else:
        print(f"scipy (gearstudy.reference.train: solve_ivp DOP853 per contact state, contact events located) from "
              f"rest (static equilibrium) over [0, {(n_settle + 1) * T0:.6g}] s ({n_settle} T0 of transient + 1 T0 "
              f"window, {(n_settle + 1) * train.harmonics[0]} {train.meshes[0].name} periods); target ext <= "
              f"{target:.2e} (the orbit's accuracy)")
        rows = []
        for rtol in (1e-8, 1e-10, 1e-12):
            t0 = time.perf_counter()
            ext, same = reference_from_rest(rtol)
            el = time.perf_counter() - t0
            met = ext <= target and same
            rows.append(dict(rtol=rtol, t=el, ext=ext, met=met))
            print(f"  rtol={rtol:7.0e} {el:7.2f} s ext={ext:.2e} regimes and impacts "
                  f"{'equal' if same else 'DIFFER'}{'  <= target' if met else ''}", flush=True)
            if met or el > 300.0:
                break
        scipy_row = next((r for r in rows if r["met"]), min(rows, key=lambda r: r["ext"]))
        times = [scipy_row["t"]]
        # plain solve_ivp on the non-smooth rhs: one shortened run, for scale
        short = 2
        k = np.arange(N + 1)
        t_eval = (short - 1) * T0 + k * (T0 / N)
        t0 = time.perf_counter()
        _, _, _, nfev = scipy_train_run(train, y_rest, 1e-8, t_eval[0], t_eval)
        el = time.perf_counter() - t0
        print(f"  plain solve_ivp DOP853 on the non-smooth rhs (written here), rtol=1e-8, max_step=1/(4 f_mesh,max), "
              f"events dδ_j/dt = 0: {short} T0 in {el:.2f} s (nfev={nfev}), ~{el * (n_settle + 1) / short:.0f} s "
              f"for the full interval (extrapolated; not selected)")
    case_times = []
    for _ in range(reps):
        for _ in range(case_reps):
            t0 = time.perf_counter()
            cli_train_case(TRAIN_FILE, TRAIN_RPM)
            case_times.append(time.perf_counter() - t0)
    if not quick and scipy_row["t"] < 60.0:  # side by side: the selected run once more after the gearstudy rounds
        t0 = time.perf_counter()
        reference_from_rest(scipy_row["rtol"])
        times.append(time.perf_counter() - t0)
        scipy_row["t"] = statistics.median(times)
    sim_times = []
    for _ in range(case_reps):
        t0 = time.perf_counter()
        simulate(train)
        sim_times.append(time.perf_counter() - t0)
    case_ms = statistics.median(case_times) * 1e3
    ratio = scipy_row["t"] / (case_ms * 1e-3)
    print(f"gearstudy case --train --json (in-process, all outputs): median {case_ms:.2f} ms, best "
          f"{min(case_times) * 1e3:.2f} ms over {len(case_times)} runs; simulate alone median "
          f"{statistics.median(sim_times) * 1e3:.2f} ms")
    how = ("extrapolated from a shortened run (--quick)" if quick else
           f"median of {len(times)} runs, rtol={scipy_row['rtol']:g}, "
           + ("ext error within the orbit's accuracy" if scipy_row["met"] else
              f"most accurate run, ext error {scipy_row['ext']:.2e} > target {target:.2e}"))
    print(f"scipy from rest to the steady state: {scipy_row['t']:.2f} s ({how}); "
          f"ratio scipy / gearstudy case = {ratio:.4g}x")
    # the propagation loop alone on the orbit (from its state at a section point), against the arithmetic
    from gearstudy.dynamics import kernel

    tab = kernel.build_tables(train, N)
    periods = 5
    kernel.propagate(tab, np.array(res.final_state), 0, tab.code_at(np.array(res.final_state), 0), 1)
    x = np.array(res.final_state)
    t0 = time.perf_counter()
    kernel.propagate(tab, x, 0, tab.code_at(x, 0), periods)
    per_step = (time.perf_counter() - t0) / (periods * N)
    limit = limit_line(f"two-stage orbit, {periods} T0 of kernel.propagate ({N} steps a T0)", tab, per_step)
    return {"case_ms": case_ms, "ratio": ratio, "scipy_s": scipy_row["t"], "gs_err": gs_err, "limit": limit}


def per_case_times(count):
    """Wall time of simulate for a fixed sample of the default study's grid and speed cases."""
    import yaml

    from gearstudy.config.study import axis, base_pair, speed_axis

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    pair0 = base_pair(config)
    g = config["grid"]
    grid = [(b, d) for d in axis(g["damping"]) for b in axis(g["backlash_m"])]
    speeds = [(f["backlash_m"], n) for f in config["figures"] for n in speed_axis(config, config["speed"])]
    rng = np.random.default_rng(0)
    pick_g = rng.choice(len(grid), count // 2, replace=False)
    pick_s = rng.choice(len(speeds), count - count // 2, replace=False)
    pairs = [apply_param(pair0, g["damping_axis"], float(grid[i][1])).replace(backlash_m=float(grid[i][0]))
             for i in pick_g]
    pairs += [pair0.replace(backlash_m=float(speeds[i][0]), speed_rpm=float(speeds[i][1])) for i in pick_s]
    opts = config.get("solver") or {}
    times = []
    for p in pairs:
        t0 = time.perf_counter()
        simulate(p, **opts)
        times.append(time.perf_counter() - t0)
    return np.array(times)


if __name__ == "__main__":
    main()

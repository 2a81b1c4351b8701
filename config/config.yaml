# Default study: the paper's gear pair (eq. (6)), Figs. 2-4 and the backlash x damping, speed and
# bifurcation studies around them.  Units: SI (m, s, N, kg).
title: "Spur gear pair with backlash of a wind-turbine gearbox: reproduction of Figs. 2-4 and parameter study"

# Parameter overrides by the paper's symbol (I1 I2 rb1 rb2 kt1 kt2 ct1 ct2 cm km em er T1 T2 z1 z2 m phi).
# Empty: every parameter has the paper's value.
params: {}

# Input speed n1 (rpm). ASSUMPTION: the paper does not give it; 1500 rpm is the high-speed shaft of a
# 50 Hz 4-pole generator (mesh frequency n1*z1/60 = 625 Hz).
speed_rpm: 1500
# "always": mesh damping c_m acts at all times, as written in eq. (6); "contact": only while teeth touch.
mesh_damping: always

solver:
  samples_per_period: 32      # samples per mesh period (raised automatically for slow meshes)
  rtol: 1.0e-8                # Poincare points must repeat to rtol * max(er, b)
  max_transient_s: 30.0       # give up ("not converged") after this much simulated time
  window_periods: 64          # recorded steady-state window (mesh periods)
  lyapunov_window_s: 1.0      # first Lyapunov averaging window (doubled until converged)
  lyapunov_max_s: 256.0       # time cap of the Lyapunov averaging (s)
  lyapunov_rel_error: 0.02    # ... which stops earlier once the error of λ1 is below 2 % of λ1
  lyapunov_exponents: null    # Benettin follows all exponents (periodic orbits: all, by Floquet)

figures:                      # the paper's figure cases
  - {name: fig2, label: "Fig. 2", backlash_m: 2.0e-5}
  - {name: fig3, label: "Fig. 3", backlash_m: 3.2e-5}
  - {name: fig4, label: "Fig. 4", backlash_m: 8.8e-5}

grid:                         # backlash x damping map at speed_rpm
  damping_axis: cm            # cm (mesh damping, N*s/m) or damping_scale (factor on ct1, ct2, cm)
  backlash_m: {from: 0.0, to: 1.0e-4, points: 26}
  damping: {from: 0.0, to: 2400.0, points: 25}
  chunk_rows: 5               # damping rows per job

speed:                        # independent cases over speed, for each figure backlash
  from: 60.0
  to: 3000.0
  points: 148
  resonance_points: 15        # extra speeds within +-5 % of each contact-mode resonance (computed)
  chunk: 45                   # speeds per job

bifurcation:                  # continuation sweeps, up and down
  backlash_m: {from: 0.0, to: 1.0e-4, points: 101}
  cm: {from: 0.0, to: 2400.0, points: 61, backlash_m: 2.0e-5}
  speed_rpm: {from: 60.0, to: 3000.0, points: 148, resonance_points: 15, backlash_m: 2.0e-5}

nolds:
  max_samples: 4000           # lyap_r is O(N^2) in time and memory

verification:
  crosscheck_periods: 20      # scipy DOP853 (event-located) vs the exact propagator, per figure case

# ---- added with issues 12 and 14 (the default study's numbers above are unchanged)
output:                       # per-study output directories (another study: give it its own)
  results: results
  report: report/output
  logs: logs

report:
  claims: auto                # the paper's claims table: auto (only for the paper's pair), always, never

km_var:                       # mesh-stiffness wave (model extension): each value at each figure backlash
  values: [0.2, 0.4]

literature: null              # the dimensionless free-shaft pair: see config/literature.yaml

# ---- added with issue 13: periodic orbits (continuation) and the regime atlas
continuation:                 # periodic-orbit continuation in speed (pseudo-arclength shooting)
  speed_rpm: {band: 0.3}      # windows n_res (1 +- band) around each primary contact resonance,
                              # n_res = 60 f_n / z1 from the contact natural frequencies (computed)
  backlash_m: figures         # the figure cases' backlash values (or a list, m)
  seed_points: 6              # brute-force seeds per window (up and down sweeps)
  max_period: 4               # period-doubled branches followed up to this period

atlas:                        # regime over speed x backlash, one shooting solve per point
  speed_rpm: {from: 60.0, to: 3000.0, points: 200, spacing: log}   # log: resolves both resonances
  backlash_m: {from: 0.0, to: 1.0e-4, points: 101}   # 1 µm steps: the figure values are grid rows
  chunk_rows: 26              # backlash rows per job

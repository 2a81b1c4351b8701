# Small end-to-end config for the test suite (same shape as config.yaml, tiny grids).
title: "gearstudy test study"
params: {}
speed_rpm: 1500
mesh_damping: always
solver:
  samples_per_period: 32
  rtol: 1.0e-8
  max_transient_s: 30.0
  window_periods: 64
  lyapunov_window_s: 0.5
  lyapunov_max_s: 8.0
figures:
  - {name: fig2, label: "Fig. 2", backlash_m: 2.0e-5}
  - {name: fig3, label: "Fig. 3", backlash_m: 3.2e-5}
  - {name: fig4, label: "Fig. 4", backlash_m: 8.8e-5}
grid:
  damping_axis: cm
  backlash_m: {from: 0.0, to: 1.0e-4, points: 5}
  damping: {from: 400.0, to: 1200.0, points: 3}
  chunk_rows: 2
speed:
  from: 100.0
  to: 3000.0
  points: 6
  resonance_points: 0   # explicit: a --configfile is merged over config/config.yaml, key by key
  chunk: 3
bifurcation:
  backlash_m: {from: 0.0, to: 1.0e-4, points: 6}
  cm: {from: 400.0, to: 1200.0, points: 4, backlash_m: 2.0e-5}
  speed_rpm: {from: 100.0, to: 3000.0, points: 5, resonance_points: 0, backlash_m: 2.0e-5}
nolds:
  max_samples: 1500
verification:
  crosscheck_periods: 5
continuation:
  speed_rpm: {band: 0.05}
  backlash_m: [2.0e-5]
  seed_points: 2
  max_period: 1
atlas:
  speed_rpm: {from: 100.0, to: 3000.0, points: 6}
  backlash_m: {from: 0.0, to: 1.0e-4, points: 4}
  chunk_rows: 2

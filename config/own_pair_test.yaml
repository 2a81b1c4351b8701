# A researcher's own gear pair (issue 14), small, for the test suite: not the paper's pair, contact-only
# mesh damping, numbers written with YAML 1.1 exponents (1e5, 2.0e8), optional sections switched off.
title: "Own pair z20/z40: backlash study"
output:
  results: results/own_pair
  report: report/output/own_pair
  logs: logs/own_pair
params:
  z1: 20
  z2: 40
  m: 4.0e-3
  I1: 0.01
  I2: 0.05
  rb1: 0.038
  rb2: 0.075
  km: 2e8
  cm: 500
  kt1: 1e5
  kt2: 1.0e5
  ct1: 5
  ct2: 5
  T1: 50
  T2: 100
  er: 10e-6
speed_rpm: 3000
mesh_damping: contact
solver:
  lyapunov_window_s: 0.25
  lyapunov_max_s: 4.0
figures:
  - {name: b30, label: "b = 30 µm", backlash_m: 30e-6}
  - {name: b50, label: "b = 50 µm", backlash_m: 5e-5}
grid:
  damping_axis: cm
  backlash_m: {from: 0.0, to: 1.0e-4, points: 3}
  damping: {from: 250.0, to: 750.0, points: 2}
  chunk_rows: 2
speed: null
bifurcation:
  backlash_m: null
  cm: {from: 250.0, to: 750.0, points: 3, backlash_m: 5e-5}
  speed_rpm: null
km_var:
  values: [0.3]
nolds:
  max_samples: 1500
verification:
  crosscheck_periods: 5
continuation: null            # config/config.yaml's continuation and atlas would be merged in otherwise
atlas: null

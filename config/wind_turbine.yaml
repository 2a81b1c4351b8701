# The NREL 5-MW drivetrain with Nejad et al.'s published gearbox (config/trains/wind_turbine.yaml):
# `snakemake --cores 2 --configfile config/wind_turbine.yaml`. Its T0 (38 rotor turns, 87 875 HSS
# mesh periods) is too long for shooting: every case is classified from a long window
# (gearstudy.dynamics.solver, "long-window"), and the continuation runs on the reduced model of the
# high-speed stage (gearstudy.gearbox.reduction), whose T0 is one mesh period.
title: "NREL 5-MW drivetrain: which gearbox stage rattles between cut-in and rated rotor speed?"
train: config/trains/wind_turbine.yaml
train_set: {}
solver:
  samples_per_period: 32        # per period of the fastest (HSS) mesh
  rtol: 1.0e-8
  max_transient_s: 30.0
  window_periods: 64
  long_transient_s: 0.3         # s: the mesh modes (≥ 40 Hz, 5 % damped) have settled
  long_window_s: 0.4            # s: the classified window (≥ 200 HSS mesh periods)
  lyapunov_window_s: 0.2
  lyapunov_max_s: 0.4
  lyapunov_exponents: 2         # λ1 (and λ2) decide the motion; the figure cases follow all 27 (sum = trace)
figures:
  - {name: rated, label: "rated torque 4.18 MN·m (LSS)"}
  - {name: partial, label: "25 % of rated torque", set: {rotor.torque: -1045018.6, generator.torque: 10845.598}}
speed:                          # rotor speeds from cut-in (6.9 rpm) to rated (12.1 rpm)
  from: 6.9
  to: 12.1
  points: 8
  resonance_points: 0
  chunk: 8
continuation:                   # periodic orbits around the mesh resonances in the operating range
  reduce_to: hss                # the HSS mesh, the rest of the drivetrain lumped rigidly at its shafts' far ends
  harmonics: [1, 2, 3]          # 2 × and 3 × the HSS mesh frequency meet its mesh mode (948 Hz) at 12.3 and 8.2 rpm
  speed_rpm: {band: 0.1, from: 6.9, to: 12.1}
  seed_points: 3
  max_period: 2
nolds: {max_samples: 4000}
verification: {crosscheck_periods: 1}
output: {results: results/wind_turbine, report: report/output/wind_turbine, logs: logs/wind_turbine}
report: {claims: never}

# The operating envelope (issue 21): hours per year in each regime per mesh, impacts per year.
# The train file holds the rated load at the rotor (its speed body), so the turbine's envelope reaches
# the drivetrain unscaled: rotor speed and rotor torque as the NREL 5-MW controller gives them.
envelope:
  turbine: nrel_5mw              # NREL/TP-500-38060 controller (gearstudy.wind.NREL_5MW)
  climate: {iec_class: I}        # the reference turbine's design class (IEC 61400-1 class I, Rayleigh 10 m/s)
  bin_width_m_s: 1.0
  availability: 0.97             # ASSUMPTION: 97 % technical availability
  speed_ratio: 1.0               # the speed body is the rotor
  torque_at_rated_N_m: null      # the train file's torques are the rated load (4.18 MN·m at the rotor)
  chunk_bins: 12

turbulence:                      # a 10-minute run (the drivetrain's 13 meshes: about 100 s of CPU)
  turbulence_class: B            # the reference turbine's design class (IEC 61400-1 class I B, I_ref 0.14)
  hub_height_m: 90.0             # NREL/TP-500-38060 Table 1-1
  duration_s: 600.0
  dt_s: 0.1                      # knots a whole number of steps apart (T0 = 188-330 s is longer)
  seed: 21
  wind_m_s: [6.0]                # below rated, where the stages lose contact often: rattle under turbulence
  chunk_bins: 1

fatigue:
  # A reduced IEC 61400-1 DLC 1.2 set (ASSUMPTION, for the study's few-minute budget): 5 bins x 2 seeds x 60 s
  # instead of every bin x 6 seeds x 600 s (23 simulated hours, about 5 CPU hours at the 5-MW's 0.22 s per simulated
  # second). The full set: seeds: 6, duration_s: 600, wind_m_s: null.
  seeds: 2
  duration_s: 60.0
  seed: 21
  wind_m_s: [6.0, 10.0, 14.0, 18.0, 22.0]
  # ASSUMPTION: S-N curves of mesh force through each mesh's static force at rated at the knee: ISO 6336-2
  # pitting (slope 6.6, 5e7 cycles) and ISO 6336-3 bending (slope 8.7, 3e6 cycles), case-hardened steel
  sn_curves:
    - {name: pitting, m: 6.6, cycles: 5.0e+7}
    - {name: bending, m: 8.7, cycles: 3.0e+6}

tolerances:
  # ASSUMPTION: the sun-planet backlash of each low-speed-stage planet scatters by ±15 µm about the
  # file's 614 µm (planet-pin position and tooth-thickness tolerances; a torsional model sees a position
  # error as a backlash difference), at 4 m/s (7.18 rpm, 0.244 MN·m under the baseline controller) where
  # that stage rattles: which planet carries the load, and which rattles, is then decided by the tolerances.
  wind_m_s: 4.0
  parameters:
    ps1.sun-p1.backlash_m: {dist: uniform, low: 5.99e-4, high: 6.29e-4}
    ps1.sun-p2.backlash_m: {dist: uniform, low: 5.99e-4, high: 6.29e-4}
    ps1.sun-p3.backlash_m: {dist: uniform, low: 5.99e-4, high: 6.29e-4}
  samples: 128
  seed: 5
  chunk: 64
  level: 0.95
  n_boot: 200
  sobol: {n_base: 32, n_resamples: 500}

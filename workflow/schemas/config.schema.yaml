$schema: "https://json-schema.org/draft/2020-12/schema"
description: gearstudy study configuration (SI units)
type: object
additionalProperties: false
x-include: [envelope.schema.yaml]   # its properties join these (gearstudy.config.read_schema)
required: [title, params, speed_rpm, mesh_damping, solver, figures, grid, speed, bifurcation, nolds, verification]
$defs:
  axis:
    type: object
    description: "an axis of evenly spaced values: from, to, points"
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number, minimum: 0, description: first value}
      to: {type: number, exclusiveMinimum: 0, description: last value}
      points: {type: integer, minimum: 2, maximum: 5000, description: number of values}
  sweep:
    type: object
    description: "a brute-force sweep with continuation (each point starts from the last one's state), up and down"
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number, minimum: 0, description: first value of the swept parameter}
      to: {type: number, exclusiveMinimum: 0, description: last value of the swept parameter}
      points: {type: integer, minimum: 2, maximum: 5000, description: number of values}
      backlash_m: {type: number, minimum: 0, maximum: 0.01, description: "backlash b (m) of the sweep (default: the pair's)"}
      direction: {enum: [up, down, both], description: "sweep direction (default both: up, then down)"}
      resonance_points: {type: integer, minimum: 0, maximum: 1000, description: "speed sweeps: extra points within ±resonance_band of each contact-mode resonance (computed)"}
      resonance_band: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "relative half-width of the refined band around a resonance (default 0.05)"}
properties:
  title: {type: string, maxLength: 300, description: "the report's title"}
  params:
    type: object
    description: "parameter overrides by the paper's symbol (SI units); empty: every parameter has the paper's value (`gearstudy case --help` lists each with unit, default and source)"
    additionalProperties: false
    properties:
      z1: {type: integer, minimum: 1, description: "pinion teeth"}
      z2: {type: integer, minimum: 1, description: "gear teeth"}
      m: {type: number, exclusiveMinimum: 0, description: "module (m)"}
      I1: {type: number, exclusiveMinimum: 0, description: "pinion rotational inertia (kg·m²)"}
      I2: {type: number, exclusiveMinimum: 0, description: "gear rotational inertia (kg·m²)"}
      rb1: {type: number, exclusiveMinimum: 0, description: "pinion base radius (m)"}
      rb2: {type: number, exclusiveMinimum: 0, description: "gear base radius (m)"}
      kt1: {type: number, minimum: 0, description: "pinion shaft torsional stiffness (N·m/rad); kt1 = kt2 = 0: free shafts"}
      kt2: {type: number, minimum: 0, description: "gear shaft torsional stiffness (N·m/rad)"}
      ct1: {type: number, minimum: 0, description: "pinion shaft torsional damping (N·m·s/rad)"}
      ct2: {type: number, minimum: 0, description: "gear shaft torsional damping (N·m·s/rad)"}
      cm: {type: number, minimum: 0, description: "mesh damping c_m (N·s/m)"}
      km: {type: number, exclusiveMinimum: 0, description: "mesh stiffness k_m (N/m)"}
      em: {type: number, description: "mean transmission error e_m (m)"}
      er: {type: number, minimum: 0, description: "transmission-error amplitude e_r (m)"}
      T1: {type: number, description: "input torque (N·m)"}
      T2: {type: number, description: "output (load) torque (N·m)"}
      phi: {type: number, description: "transmission-error phase φ (rad)"}
  speed_rpm: {type: number, exclusiveMinimum: 0, maximum: 100000, description: "input speed n1 (rpm). ASSUMPTION: not in the paper; 1500 rpm is the high-speed shaft of a 50 Hz 4-pole generator (mesh frequency n1·z1/60 = 625 Hz)"}
  mesh_damping: {enum: [always, contact], description: "always: mesh damping c_m acts at all times, as written in eq. (6); contact: only while teeth touch"}
  solver:
    type: object
    description: "the solver options (gearstudy.solver.SolverOptions)"
    additionalProperties: false
    properties:
      samples_per_period: {type: integer, minimum: 8, maximum: 4096, description: "samples per mesh period (raised automatically for slow meshes)"}
      rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "steady when the Poincaré points repeat to rtol·max(e_r, b)"}
      max_transient_s: {type: number, exclusiveMinimum: 0, maximum: 10000, description: "give up (not converged) after this much simulated time (s)"}
      window_periods: {type: integer, minimum: 2, maximum: 100000, description: "recorded steady-state window (mesh periods)"}
      lyapunov_window_s: {type: number, exclusiveMinimum: 0, description: "first Lyapunov averaging window (s), doubled until converged"}
      lyapunov_max_s: {type: number, exclusiveMinimum: 0, description: "Benettin's time cap (s): the averaging stops there if lyapunov_rel_error is not met (default 256)"}
      lyapunov_rel_error: {type: number, exclusiveMinimum: 0, description: "Benettin's precision target: the averaging window doubles until the batch-means error of λ1 is below this fraction of |λ1|, or lyapunov_max_s (default 0.02)"}
      lyapunov_exponents: {type: [integer, "null"], minimum: 1, description: "Benettin: how many leading exponents it follows (null: all)"}
  figures:
    type: array
    minItems: 1
    description: "the figure cases (the paper's Figs. 2–4 by default): a three-panel figure, nolds and a scipy cross-check each"
    items:
      type: object
      additionalProperties: false
      required: [name, backlash_m]
      properties:
        name: {type: string, pattern: "^[a-z][a-z0-9_]*$", description: "the case's name (file names, table rows)"}
        label: {type: string, description: "the case's label in figures and the report"}
        backlash_m: {type: number, minimum: 0, maximum: 0.01, description: "backlash b (m) of this case"}
  grid:
    type: [object, "null"]
    description: "the backlash × damping grid at speed_rpm (regime, LLE and motion maps, influence tables, claims); null: no grid"
    additionalProperties: false
    required: [damping_axis, backlash_m, damping, chunk_rows]
    properties:
      damping_axis: {enum: [cm, damping_scale], description: "cm (mesh damping, N·s/m) or damping_scale (a factor on ct1, ct2, cm)"}
      backlash_m: {$ref: "#/$defs/axis", description: "the backlash axis (m)"}
      damping: {$ref: "#/$defs/axis", description: "the damping axis (cm in N·s/m, or the damping_scale factor)"}
      chunk_rows: {type: integer, minimum: 1, description: "damping rows per job"}
  speed:
    type: [object, "null"]
    description: "independent cases over speed, for each figure backlash; null: no speed grid"
    additionalProperties: false
    required: [from, to, points, chunk]
    properties:
      from: {type: number, exclusiveMinimum: 0, description: lowest speed (rpm)}
      to: {type: number, exclusiveMinimum: 0, description: highest speed (rpm)}
      points: {type: integer, minimum: 2, maximum: 5000, description: evenly spaced speeds}
      chunk: {type: integer, minimum: 1, description: speeds per job}
      resonance_points: {type: integer, minimum: 0, maximum: 1000, description: "extra speeds within ±resonance_band of each contact-mode resonance (computed)"}
      resonance_band: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "relative half-width of the refined band (default 0.05)"}
  bifurcation:
    type: [object, "null"]
    description: "continuation sweeps, up and down, keyed by the swept parameter; null: no sweeps; a sweep set to null is off"
    additionalProperties: false
    properties:
      backlash_m: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}], description: "sweep of the backlash b (m)"}
      cm: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}], description: "sweep of the mesh damping c_m (N·s/m)"}
      speed_rpm: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}], description: "sweep of the input speed (rpm)"}
      damping_scale: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}], description: "sweep of a factor on ct1, ct2, cm"}
  output:
    type: object
    description: "per-study output directories, relative to the working directory (another study: give it its own)"
    additionalProperties: false
    properties:
      results: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$", description: "tables, figures, provenance"}
      report: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$", description: "report.html and report.pdf"}
      logs: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$", description: "job logs and benchmark files"}
  report:
    type: object
    description: the report
    additionalProperties: false
    properties:
      claims: {enum: [auto, always, never], description: "the paper's claims table: auto (only for the paper's pair), always, never"}
  km_var:
    type: [object, "null"]
    description: "the mesh-stiffness wave at the figure cases (model extension); null: off"
    additionalProperties: false
    required: [values]
    properties:
      values: {type: array, minItems: 1, maxItems: 20, items: {type: number, minimum: 0}, description: "km_var values, each run at each figure backlash"}
  literature:
    type: [object, "null"]
    description: "the literature study: the free-shaft gear pair of the literature, in dimensionless form (see config/literature.yaml); null: off"
    additionalProperties: false
    required: [nondim, Omega, portrait_Omega]
    properties:
      nondim:
        type: object
        description: "the dimensionless pair (ζ, F, ε), mapped onto the paper's inertias, radii, k_m and torques"
        additionalProperties: false
        required: [zeta, load_F, er_over_b]
        properties:
          zeta: {type: number, exclusiveMinimum: 0, description: "mesh damping ratio ζ"}
          load_F: {type: number, exclusiveMinimum: 0, description: "mean load F = F_m/(k_m b)"}
          er_over_b: {type: number, exclusiveMinimum: 0, description: "excitation ε = e_r/b"}
      Omega:
        type: object
        description: "the sweep in the frequency ratio Ω = ω/ω_n (continued up and down)"
        additionalProperties: false
        required: [from, to, points]
        properties:
          from: {type: number, exclusiveMinimum: 0, description: first Ω}
          to: {type: number, exclusiveMinimum: 0, description: last Ω}
          points: {type: integer, minimum: 2, maximum: 5000, description: number of values}
          direction: {enum: [up, down, both], description: sweep direction}
      portrait_Omega: {type: number, exclusiveMinimum: 0, description: "Ω of the chaotic orbit drawn as phase portrait and Poincaré section"}
      continuation:
        type: [object, "null"]
        description: "the pair continued in Ω (softening jump, coexisting orbits), and basins; null: off"
        additionalProperties: false
        required: [Omega, seed_points, max_period]
        properties:
          nondim:
            type: object
            description: "the dimensionless pair continued (default: the nondim above)"
            additionalProperties: false
            required: [zeta, load_F, er_over_b]
            properties:
              zeta: {type: number, exclusiveMinimum: 0, description: "mesh damping ratio ζ"}
              load_F: {type: number, exclusiveMinimum: 0, description: "mean load F = F_m/(k_m b)"}
              er_over_b: {type: number, exclusiveMinimum: 0, description: "excitation ε = e_r/b"}
          Omega:
            type: object
            description: the Ω range of the continuation
            additionalProperties: false
            required: [from, to]
            properties:
              from: {type: number, exclusiveMinimum: 0, description: lowest Ω}
              to: {type: number, exclusiveMinimum: 0, description: highest Ω}
          seed_points: {type: integer, minimum: 2, maximum: 100, description: brute-force seeds (up and down sweeps)}
          max_period: {type: integer, minimum: 1, maximum: 16, description: period-doubled branches followed up to this period}
          basins:
            type: [object, "null"]
            description: "basins of attraction of the coexisting orbits on the section (δ/b, δ'/(b ω_n)); null: off"
            additionalProperties: false
            required: [Omega, points]
            properties:
              Omega: {type: number, exclusiveMinimum: 0, description: Ω of the basins}
              points: {type: integer, minimum: 4, maximum: 400, description: "starts per axis (points × points)"}
              x_range: {type: number, exclusiveMinimum: 0, description: "δ/b in [−x_range, x_range]"}
              x_rate_range: {type: number, exclusiveMinimum: 0, description: "δ'/(b ω_n) in [−x_rate_range, x_rate_range]"}
      portrait_periods: {type: integer, minimum: 16, maximum: 100000, description: excitation periods of the phase portrait and Poincaré section}
      km_var:
        type: [object, "null"]
        description: "the mesh-stiffness wave on the paper's pair: a speed sweep for each value; null: off"
        additionalProperties: false
        required: [values, backlash_m, speed_rpm]
        properties:
          values: {type: array, minItems: 1, maxItems: 10, items: {type: number, minimum: 0}, description: km_var values}
          backlash_m: {type: number, minimum: 0, maximum: 0.01, description: backlash b (m)}
          speed_rpm:
            type: object
            description: the speed sweep (rpm)
            additionalProperties: false
            required: [from, to, points]
            properties:
              from: {type: number, exclusiveMinimum: 0, description: lowest speed (rpm)}
              to: {type: number, exclusiveMinimum: 0, description: highest speed (rpm)}
              points: {type: integer, minimum: 2, maximum: 5000, description: number of speeds}
  continuation:
    type: [object, "null"]
    description: "periodic-orbit continuation in speed (pseudo-arclength shooting) around both primary contact resonances; null: off"
    additionalProperties: false
    required: [speed_rpm, backlash_m]
    properties:
      speed_rpm:
        type: object
        description: "the speed windows n_res·(1 ± band) around each primary contact resonance, n_res = 60 f_n / z1 from the contact natural frequencies (computed)"
        additionalProperties: false
        required: [band]
        properties:
          band: {type: number, exclusiveMinimum: 0, maximum: 0.9, description: "relative half-width of a window"}
      backlash_m:
        description: "figures: the figure cases' backlash values, or a list (m); one job per value"
        anyOf:
          - {const: figures}
          - {type: array, minItems: 1, maxItems: 20, items: {type: number, minimum: 0, maximum: 0.01}}
      seed_points: {type: integer, minimum: 2, maximum: 100, description: "brute-force seeds per window (up and down sweeps)"}
      max_period: {type: integer, minimum: 1, maximum: 16, description: "period-doubled branches followed up to this period"}
      ds_max: {type: number, exclusiveMinimum: 0, maximum: 1, description: "largest pseudo-arclength step (scaled units)"}
  atlas:
    type: [object, "null"]
    description: "the regime atlas over speed × backlash, one shooting solve per point, with the grazing margins; null: off"
    additionalProperties: false
    required: [speed_rpm, backlash_m, chunk_rows]
    properties:
      speed_rpm:
        type: object
        description: the speed axis (rpm)
        additionalProperties: false
        required: [from, to, points]
        properties:
          from: {type: number, exclusiveMinimum: 0, description: lowest speed (rpm)}
          to: {type: number, exclusiveMinimum: 0, description: highest speed (rpm)}
          points: {type: integer, minimum: 2, maximum: 5000, description: number of speeds}
          spacing: {enum: [linear, log], description: "linear or log (log resolves both resonances)"}
      backlash_m: {$ref: "#/$defs/axis", description: "the backlash axis (m); 1 µm steps make the figure values grid rows"}
      chunk_rows: {type: integer, minimum: 1, description: backlash rows per job}
  nolds:
    type: object
    description: "nolds' lyap_r (Rosenstein), the data-driven cross-check on the δ series of the figure cases"
    additionalProperties: false
    required: [max_samples]
    properties:
      max_samples: {type: integer, minimum: 200, maximum: 10000, description: "series cap: lyap_r is O(N²) in time and memory"}
  verification:
    type: object
    description: the independent cross-check of the figure cases
    additionalProperties: false
    required: [crosscheck_periods]
    properties:
      crosscheck_periods: {type: integer, minimum: 1, maximum: 1000, description: "mesh periods of scipy DOP853 (event-located) vs the exact propagator, per figure case"}

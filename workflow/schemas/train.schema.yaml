$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  gearstudy gear-train study configuration (SI units): a config with `train` is a train study; it is
  complete in itself (not merged over config/config.yaml). Every parameter of the train is in its train
  file; `train_set` and `figures[].set` change some of them (keys as `gearstudy case --set`).
type: object
additionalProperties: false
x-include: [envelope.schema.yaml]   # its properties join these (gearstudy.config.read_schema)
required: [title, train, figures]
$defs:
  axis:
    type: object
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number, minimum: 0, description: first value}
      to: {type: number, exclusiveMinimum: 0, description: last value}
      points: {type: integer, minimum: 2, maximum: 5000, description: number of values}
  sweep:
    type: object
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number, description: first value}
      to: {type: number, description: last value}
      points: {type: integer, minimum: 2, maximum: 5000, description: number of values}
      direction: {enum: [up, down, both], default: both, description: sweep direction}
      resonance_points: {type: integer, minimum: 0, maximum: 1000, default: 0,
                         description: "speed sweeps: extra points within ±resonance_band of every contact resonance"}
      resonance_band: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: "relative half-width of the refined band"}
  overrides:
    type: object
    description: "parameter changes, keys as `gearstudy case --set`: speed_rpm, <mesh>.<key>, <body>.inertia, mesh_damping"
    additionalProperties: {type: [number, string], description: "the new value (a number; always or contact for mesh_damping)"}
    propertyNames: {pattern: "^(speed_rpm|mesh_damping|[A-Za-z0-9_][A-Za-z0-9_.-]*\\.[A-Za-z0-9_]+)$"}
properties:
  title: {type: string, maxLength: 300, description: the report's title}
  train: {type: string, description: "the train file (YAML, docs/trains.md), relative to the working directory"}
  train_spec: {type: object, description: "the train file's content (set by the workflow when it loads the file)"}
  train_set: {$ref: "#/$defs/overrides", default: {}, description: "changes to the train file's parameters for the whole study"}
  solver:
    type: object
    default: {}
    additionalProperties: false
    description: the solver options (gearstudy.solver.SolverOptions)
    properties:
      samples_per_period: {type: integer, minimum: 8, maximum: 4096, description: "samples per period of the fastest mesh"}
      rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "steady when the Poincaré points repeat to rtol·max(e_r, b)"}
      max_transient_s: {type: number, exclusiveMinimum: 0, maximum: 10000, description: "give up (not converged) after this much simulated time (s)"}
      window_periods: {type: integer, minimum: 8, maximum: 100000, description: "recorded window, periods of the fastest mesh"}
      lyapunov_window_s: {type: number, exclusiveMinimum: 0, description: "first Lyapunov averaging window (s), doubled until converged"}
      lyapunov_max_s: {type: number, exclusiveMinimum: 0, description: "Benettin's time cap (s): the averaging stops there if lyapunov_rel_error is not met (default 256)"}
      lyapunov_rel_error: {type: number, exclusiveMinimum: 0, description: "Benettin's precision target: the averaging window doubles until the batch-means error of λ1 is below this fraction of |λ1|, or lyapunov_max_s (default 0.02)"}
      lyapunov_exponents: {type: [integer, "null"], minimum: 1, description: "Benettin: how many leading exponents it follows (null: all)"}
      long_transient_s: {type: number, exclusiveMinimum: 0, description: "T0 too long for shooting (long-window fallback): transient (s)"}
      long_window_s: {type: number, exclusiveMinimum: 0, description: "T0 too long for shooting: the classified window (s)"}
  figures:
    type: array
    minItems: 1
    description: "the figure cases: the study's train with some parameters set"
    items:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {type: string, pattern: "^[a-z][a-z0-9_]*$", description: "the case's name (file names, table rows)"}
        label: {type: string, description: "the case's label in figures and the report"}
        set: {$ref: "#/$defs/overrides", description: "the parameters this case changes"}
  grid:
    type: [object, "null"]
    description: "a grid over two parameters x, y of one mesh; their axes are given under their names"
    required: [mesh, x, y, chunk_rows]
    properties:
      mesh: {type: string, description: "the mesh whose parameters x and y are (a mesh name of the train)"}
      x: {enum: [backlash_m, cm, km, em, er, km_var, phi], description: "the parameter on the x axis"}
      y: {enum: [backlash_m, cm, km, em, er, km_var, phi], description: "the parameter on the y axis"}
      chunk_rows: {type: integer, minimum: 1, description: "y rows per job"}
    additionalProperties: {$ref: "#/$defs/axis", description: "the axis of x or y, under its name (e.g. backlash_m: {from, to, points})"}
  speed:
    type: [object, "null"]
    description: "independent cases over the speed of the train's speed body, for each figure case"
    additionalProperties: false
    required: [from, to, points, chunk]
    properties:
      from: {type: number, exclusiveMinimum: 0, description: "lowest speed (rpm)"}
      to: {type: number, exclusiveMinimum: 0, description: "highest speed (rpm)"}
      points: {type: integer, minimum: 2, maximum: 5000, description: "evenly spaced speeds"}
      chunk: {type: integer, minimum: 1, description: "speeds per job"}
      resonance_points: {type: integer, minimum: 0, maximum: 1000, default: 0, description: "extra speeds within ±resonance_band of every contact resonance of the train (computed)"}
      resonance_band: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: "relative half-width of the refined band"}
  bifurcation:
    type: [object, "null"]
    description: "continuation sweeps (up and down), keyed by the train parameter swept"
    propertyNames: {pattern: "^(speed_rpm|[A-Za-z0-9_][A-Za-z0-9_.-]*\\.[A-Za-z0-9_]+)$"}
    additionalProperties: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}], description: "a sweep of the parameter named by the key: speed_rpm, <mesh>.<key> or <body>.inertia; null: off"}
  continuation:
    type: [object, "null"]
    description: "periodic-orbit continuation in speed of every figure case, around every contact resonance of the train"
    additionalProperties: false
    required: [speed_rpm]
    properties:
      speed_rpm:
        type: object
        description: "the speed windows around every contact resonance n_res of the train"
        additionalProperties: false
        required: [band]
        properties:
          band: {type: number, exclusiveMinimum: 0, maximum: 0.9, description: "window n_res·(1 ± band)"}
          from: {type: number, minimum: 0, description: "no window below this speed"}
          to: {type: number, exclusiveMinimum: 0, description: "no window above this speed"}
      seed_points: {type: integer, minimum: 2, maximum: 100, default: 4, description: "brute-force seeds per window (up and down sweeps)"}
      max_period: {type: integer, minimum: 1, maximum: 16, default: 2, description: "period-doubled branches followed up to this period"}
      ds_max: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05, description: "largest pseudo-arclength step (scaled units)"}
      harmonics:
        type: array
        minItems: 1
        items: {type: integer, minimum: 1, maximum: 10}
        default: [1]
        description: "the mesh-frequency harmonics h whose resonances (h·f_mesh at a natural frequency) get a window"
      reduce_to: {type: string, description: "continue the reduced model of this planetary stage or parallel mesh (gearstudy.reduction: the rest of the train lumped rigidly), for a train whose T0 is too long for shooting; speeds stay those of the study's speed body"}
  atlas:
    type: [object, "null"]
    description: "regime of every mesh over speed × one mesh's backlash"
    additionalProperties: false
    required: [mesh, speed_rpm, backlash_m, chunk_rows]
    properties:
      mesh: {type: string, description: "the mesh whose backlash is the second axis"}
      speed_rpm:
        type: object
        description: the speed axis (rpm)
        additionalProperties: false
        required: [from, to, points]
        properties:
          from: {type: number, exclusiveMinimum: 0, description: lowest speed (rpm)}
          to: {type: number, exclusiveMinimum: 0, description: highest speed (rpm)}
          points: {type: integer, minimum: 2, maximum: 5000, description: number of speeds}
          spacing: {enum: [linear, log], default: linear, description: linear or log}
      backlash_m: {$ref: "#/$defs/axis", description: "the backlash axis (m) of that mesh"}
      chunk_rows: {type: integer, minimum: 1, description: backlash rows per job}
  nolds:
    type: object
    default: {max_samples: 4000}
    description: "nolds' lyap_r (Rosenstein), the data-driven cross-check on the δ series of the figure cases"
    additionalProperties: false
    properties:
      max_samples: {type: integer, minimum: 200, maximum: 10000, description: "series cap: lyap_r is O(N²) in time and memory"}
  verification:
    type: object
    default: {crosscheck_periods: 1}
    description: the independent cross-check of the figure cases (gearstudy.reference_train)
    additionalProperties: false
    properties:
      crosscheck_periods: {type: integer, minimum: 1, maximum: 100, default: 1,
                           description: "fundamental periods integrated by the independent reference per figure case"}
  output:
    type: object
    description: "per-study output directories, relative to the working directory"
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
      claims: {enum: [auto, always, never], default: never, description: "the paper's claims table (never: a train is not the paper's pair)"}
  km_var: {type: "null", description: "not for trains: the stiffness wave is a mesh key (km_var, contact_ratio) of the train file"}
  literature: {type: "null", description: "not for trains (the literature study is the pair's)"}

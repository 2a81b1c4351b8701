$schema: "https://json-schema.org/draft/2020-12/schema"
description: gearstudy study configuration (SI units)
type: object
additionalProperties: false
required: [title, params, speed_rpm, mesh_damping, solver, figures, grid, speed, bifurcation, nolds, verification]
$defs:
  axis:
    type: object
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number, minimum: 0}
      to: {type: number, exclusiveMinimum: 0}
      points: {type: integer, minimum: 2, maximum: 5000}
  sweep:
    type: object
    additionalProperties: false
    required: [from, to, points]
    properties:
      from: {type: number, minimum: 0}
      to: {type: number, exclusiveMinimum: 0}
      points: {type: integer, minimum: 2, maximum: 5000}
      backlash_m: {type: number, minimum: 0, maximum: 0.01}
      direction: {enum: [up, down, both]}
      resonance_points: {type: integer, minimum: 0, maximum: 1000}
      resonance_band: {type: number, exclusiveMinimum: 0, maximum: 0.5}
properties:
  title: {type: string, maxLength: 300}
  params:
    type: object
    additionalProperties: false
    properties:
      z1: {type: integer, minimum: 1}
      z2: {type: integer, minimum: 1}
      m: {type: number, exclusiveMinimum: 0}
      I1: {type: number, exclusiveMinimum: 0}
      I2: {type: number, exclusiveMinimum: 0}
      rb1: {type: number, exclusiveMinimum: 0}
      rb2: {type: number, exclusiveMinimum: 0}
      kt1: {type: number, minimum: 0}
      kt2: {type: number, minimum: 0}
      ct1: {type: number, minimum: 0}
      ct2: {type: number, minimum: 0}
      cm: {type: number, minimum: 0}
      km: {type: number, exclusiveMinimum: 0}
      em: {type: number}
      er: {type: number, minimum: 0}
      T1: {type: number}
      T2: {type: number}
      phi: {type: number}
  speed_rpm: {type: number, exclusiveMinimum: 0, maximum: 100000}
  mesh_damping: {enum: [always, contact]}
  solver:
    type: object
    additionalProperties: false
    properties:
      samples_per_period: {type: integer, minimum: 8, maximum: 4096}
      rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01}
      max_transient_s: {type: number, exclusiveMinimum: 0, maximum: 10000}
      window_periods: {type: integer, minimum: 8, maximum: 100000}
      lyapunov_window_s: {type: number, exclusiveMinimum: 0}
      lyapunov_max_s: {type: number, exclusiveMinimum: 0}
  figures:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, backlash_m]
      properties:
        name: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
        label: {type: string}
        backlash_m: {type: number, minimum: 0, maximum: 0.01}
  grid:
    type: [object, "null"]     # null: no backlash x damping grid (maps, influence tables, claims)
    additionalProperties: false
    required: [damping_axis, backlash_m, damping, chunk_rows]
    properties:
      damping_axis: {enum: [cm, damping_scale]}
      backlash_m: {$ref: "#/$defs/axis"}
      damping: {$ref: "#/$defs/axis"}
      chunk_rows: {type: integer, minimum: 1}
  speed:
    type: [object, "null"]     # null: no speed grid
    additionalProperties: false
    required: [from, to, points, chunk]
    properties:
      from: {type: number, exclusiveMinimum: 0}
      to: {type: number, exclusiveMinimum: 0}
      points: {type: integer, minimum: 2, maximum: 5000}
      chunk: {type: integer, minimum: 1}
      resonance_points: {type: integer, minimum: 0, maximum: 1000}
      resonance_band: {type: number, exclusiveMinimum: 0, maximum: 0.5}
  bifurcation:
    type: [object, "null"]     # null: no sweeps; a sweep set to null is off
    additionalProperties: false
    properties:
      backlash_m: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}]}
      cm: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}]}
      speed_rpm: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}]}
      damping_scale: {anyOf: [{$ref: "#/$defs/sweep"}, {type: "null"}]}
  output:                      # per-study output directories (relative to the working directory)
    type: object
    additionalProperties: false
    properties:
      results: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"}
      report: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"}
      logs: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"}
  report:
    type: object
    additionalProperties: false
    properties:
      claims: {enum: [auto, always, never]}
  km_var:                      # mesh-stiffness wave at the figure cases (model extension)
    type: [object, "null"]
    additionalProperties: false
    required: [values]
    properties:
      values: {type: array, minItems: 1, maxItems: 20, items: {type: number, minimum: 0}}
  literature:                  # the free-shaft gear pair of the literature, in dimensionless form
    type: [object, "null"]
    additionalProperties: false
    required: [nondim, Omega, portrait_Omega]
    properties:
      nondim:
        type: object
        additionalProperties: false
        required: [zeta, load_F, er_over_b]
        properties:
          zeta: {type: number, exclusiveMinimum: 0}
          load_F: {type: number, exclusiveMinimum: 0}
          er_over_b: {type: number, exclusiveMinimum: 0}
      Omega:
        type: object
        additionalProperties: false
        required: [from, to, points]
        properties:
          from: {type: number, exclusiveMinimum: 0}
          to: {type: number, exclusiveMinimum: 0}
          points: {type: integer, minimum: 2, maximum: 5000}
          direction: {enum: [up, down, both]}
      portrait_Omega: {type: number, exclusiveMinimum: 0}
      continuation:            # the pair continued in Omega (softening jump, coexisting orbits), basins
        type: [object, "null"]
        additionalProperties: false
        required: [Omega]
        properties:
          nondim:              # default: the nondim above
            type: object
            additionalProperties: false
            required: [zeta, load_F, er_over_b]
            properties:
              zeta: {type: number, exclusiveMinimum: 0}
              load_F: {type: number, exclusiveMinimum: 0}
              er_over_b: {type: number, exclusiveMinimum: 0}
          Omega:
            type: object
            additionalProperties: false
            required: [from, to]
            properties:
              from: {type: number, exclusiveMinimum: 0}
              to: {type: number, exclusiveMinimum: 0}
          seed_points: {type: integer, minimum: 2, maximum: 100}
          max_period: {type: integer, minimum: 1, maximum: 16}
          basins:
            type: [object, "null"]
            additionalProperties: false
            required: [Omega, points]
            properties:
              Omega: {type: number, exclusiveMinimum: 0}
              points: {type: integer, minimum: 4, maximum: 400}
              x_range: {type: number, exclusiveMinimum: 0}        # delta/b in [-x_range, x_range]
              x_rate_range: {type: number, exclusiveMinimum: 0}   # delta'/(b omega_n) in [-r, r]
      portrait_periods: {type: integer, minimum: 16, maximum: 100000}
      km_var:
        type: [object, "null"]
        additionalProperties: false
        required: [values, backlash_m, speed_rpm]
        properties:
          values: {type: array, minItems: 1, maxItems: 10, items: {type: number, minimum: 0}}
          backlash_m: {type: number, minimum: 0, maximum: 0.01}
          speed_rpm:
            type: object
            additionalProperties: false
            required: [from, to, points]
            properties:
              from: {type: number, exclusiveMinimum: 0}
              to: {type: number, exclusiveMinimum: 0}
              points: {type: integer, minimum: 2, maximum: 5000}
  continuation:                # periodic-orbit continuation in speed around both contact resonances
    type: [object, "null"]
    additionalProperties: false
    required: [speed_rpm, backlash_m]
    properties:
      speed_rpm:
        type: object
        additionalProperties: false
        required: [band]
        properties:
          band: {type: number, exclusiveMinimum: 0, maximum: 0.9}
      backlash_m:
        anyOf:
          - {const: figures}
          - {type: array, minItems: 1, maxItems: 20, items: {type: number, minimum: 0, maximum: 0.01}}
      seed_points: {type: integer, minimum: 2, maximum: 100}
      max_period: {type: integer, minimum: 1, maximum: 16}
      ds_max: {type: number, exclusiveMinimum: 0, maximum: 1}
  atlas:                       # regime atlas over speed x backlash (one shooting solve per point)
    type: [object, "null"]
    additionalProperties: false
    required: [speed_rpm, backlash_m, chunk_rows]
    properties:
      speed_rpm:
        type: object
        additionalProperties: false
        required: [from, to, points]
        properties:
          from: {type: number, exclusiveMinimum: 0}
          to: {type: number, exclusiveMinimum: 0}
          points: {type: integer, minimum: 2, maximum: 5000}
          spacing: {enum: [linear, log]}
      backlash_m: {$ref: "#/$defs/axis"}
      chunk_rows: {type: integer, minimum: 1}
  nolds:
    type: object
    additionalProperties: false
    required: [max_samples]
    properties:
      max_samples: {type: integer, minimum: 200, maximum: 10000}
  verification:
    type: object
    additionalProperties: false
    required: [crosscheck_periods]
    properties:
      crosscheck_periods: {type: integer, minimum: 1, maximum: 1000}

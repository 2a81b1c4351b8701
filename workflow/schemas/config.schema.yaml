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
    type: object
    additionalProperties: false
    required: [damping_axis, backlash_m, damping, chunk_rows]
    properties:
      damping_axis: {enum: [cm, damping_scale]}
      backlash_m: {$ref: "#/$defs/axis"}
      damping: {$ref: "#/$defs/axis"}
      chunk_rows: {type: integer, minimum: 1}
  speed:
    type: object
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
    type: object
    additionalProperties: false
    properties:
      backlash_m: {$ref: "#/$defs/sweep"}
      cm: {$ref: "#/$defs/sweep"}
      speed_rpm: {$ref: "#/$defs/sweep"}
      damping_scale: {$ref: "#/$defs/sweep"}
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

$schema: "https://json-schema.org/draft/2020-12/schema"
description: rpr3alg config (numbers are validated as decimal text by rpr3alg.config)
type: object
additionalProperties: false
properties:
  geometries:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [A2x, A3x, A3y, d1, d2, d3]
      properties:
        A2x: {type: [string, number]}
        A3x: {type: [string, number]}
        A3y: {type: [string, number]}
        d1: {type: [string, number]}
        d2: {type: [string, number]}
        d3: {type: [string, number]}
  slices:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [geometry, rho1]
      properties:
        geometry: {type: string}
        rho1: {type: [string, number]}
  precision_digits:
    type: [string, integer]
    default: "90"
  method:
    type: string
    enum: [paper, kernel]
    default: paper
  curves:
    type: object
    additionalProperties: false
    properties:
      tolerance: {type: [string, number]}
  modes:
    type: object
    additionalProperties: false
    properties:
      box:
        oneOf:
          - {type: array, minItems: 4, maxItems: 4, items: {type: [string, number]}}
          - {type: string, enum: [auto]}
      resolution: {type: [string, integer]}
      config_resolution: {type: [string, integer]}
  sweeps:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [geometry, rho1]
      properties:
        geometry: {type: string}
        digits: {type: [string, integer]}
        rho1:
          type: object
          additionalProperties: false
          required: [from, to, step]
          properties:
            from: {type: [string, number]}
            to: {type: [string, number]}
            step: {type: [string, number]}
  sweep_batches: {type: [string, integer]}
  panels:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [geometry, rho1]
      properties:
        geometry: {type: string}
        rho1: {type: array, items: {type: [string, number]}}
  trajectories:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [geometry, rho1, cusp]
      properties:
        geometry: {type: string}
        rho1: {type: [string, number]}
        cusp: {type: string}
        radius: {type: [string, number]}
        contrast: {type: boolean}
  conjecture:
    type: object
    additionalProperties: false
    properties:
      seed: {type: [string, integer]}
      geometries: {type: [string, integer]}
      slices: {type: [string, integer]}
      batches: {type: [string, integer]}
      digits: {type: [string, integer]}
  max_cusps:
    type: object
    additionalProperties: false
    properties:
      seed: {type: [string, integer]}
      geometries: {type: [string, integer]}
      include: {type: array, items: {type: string}}
      from: {type: [string, number]}
      to: {type: [string, number]}
      batches: {type: [string, integer]}
      digits: {type: [string, integer]}
required: [geometries]

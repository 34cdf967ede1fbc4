$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  granflow workflow configuration (config.yaml). Science parameters only; defaults are
  filled in by snakemake.utils.validate.
type: object
additionalProperties: false

$defs:
  grid:
    description: >
      A grid: explicit decimal values, {values: [...]}, or {start, stop, num, spacing}
      (spacing linear, log, or log_d = geometric in 1 - value).
    oneOf:
      - type: array
        items: {type: number}
        minItems: 1
      - type: object
        additionalProperties: false
        required: [values]
        properties:
          values: {type: array, items: {type: number}, minItems: 1}
      - type: object
        additionalProperties: false
        required: [start, stop, num]
        properties:
          start: {type: number}
          stop: {type: number}
          num: {type: integer, minimum: 1}
          spacing: {type: string, enum: [linear, log, log_d], description: "default linear"}
  eps_values:
    description: restitution coefficients, 0 <= eps < 1
    type: array
    minItems: 1
    items: {type: number, minimum: 0, exclusiveMaximum: 1}
  convention:
    type: string
    enum: [paper, consistent]
  gas_model:
    type: string
    enum: [dilute_elastic, sheared_enskog, maxwell, bgk]

properties:
  models:
    description: gas models whose dataset results/kinetic/<model>.nc is built
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/gas_model"}
    additionalProperties:
      type: [object, "null"]
      additionalProperties: false
      properties:
        eps:
          description: eps values stored in addition to those the scenes need
          type: array
          items: {type: number, minimum: 0, exclusiveMaximum: 1}
          default: []
    default:
      dilute_elastic: {}
      sheared_enskog: {}
      maxwell: {}
      bgk: {}
  conventions:
    description: conventions stored in every model dataset (physics.md A)
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/convention"}
    default: [paper, consistent]
  phi_grids:
    description: named packing-fraction grids, values in (0, 1)
    type: object
    required: [paper]
    additionalProperties: {$ref: "#/$defs/grid"}
    default:
      paper: {start: 0.002, stop: 0.6, num: 300}
  transitions:
    description: regime transitions (minima of mu(phi)) written to results/kinetic/transitions.nc
    type: object
    additionalProperties: false
    properties:
      eps: {$ref: "#/$defs/grid", default: {start: 0.5, stop: 0.9999, num: 120, spacing: log_d}}
      phi_range:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        minItems: 2
        maxItems: 2
        default: [0.001, 0.6]
      n_scan: {type: integer, minimum: 10, default: 1200, description: points of the scan before Brent refinement}
      conventions:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/convention"}
        default: [paper, consistent]
    default: {}
  scenes:
    description: one figure each, results/figures/<scene>.png and .pdf
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [figure, models, eps]
      properties:
        figure: {type: string, description: "the paper's figure label (or the scene name for new figures)"}
        title: {type: string, default: ""}
        models:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/gas_model"}
        variants:
          description: model -> variants drawn (default the model's default variant)
          type: object
          propertyNames: {$ref: "#/$defs/gas_model"}
          additionalProperties: {type: array, items: {type: string}, minItems: 1}
          default: {}
        conventions:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/convention"}
          default: [paper]
        eps: {$ref: "#/$defs/eps_values"}
        phi:
          description: name of a phi_grids entry, or an inline grid
          oneOf:
            - type: string
            - {$ref: "#/$defs/grid"}
          default: paper
        outputs:
          description: variables drawn
          type: array
          minItems: 1
          items: {type: string}
          default: [mu]
        transitions: {type: boolean, default: false, description: "mark the minima of mu from transitions.nc"}
        model_datasets: {type: boolean, default: true, description: "whether the figure reads the model datasets"}
        ylabel: {type: string}
        linestyles: {type: array, items: {type: string}, minItems: 1}
        script: {type: string, description: "figure script under workflow/scripts/ (default fig_<scene>.py)"}
required: [scenes]

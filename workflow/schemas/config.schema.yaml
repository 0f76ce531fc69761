$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of one scene of the wrinkle workflow
type: object
additionalProperties: false
required: [scene, nu, paper_values, fig3, fig4, fig5, fig6, accuracy, fe, path, accuracy_path,
           multistability]
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  logrange:
    type: object
    additionalProperties: false
    required: [min, max, num]
    properties:
      min: {$ref: "#/$defs/positive"}
      max: {$ref: "#/$defs/positive"}
      num: {type: integer, minimum: 2, maximum: 2000}
properties:
  scene:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: name of the scene; outputs go to results/<scene>/
  nu:
    type: number
    exclusiveMinimum: -1
    exclusiveMaximum: 0.5
    description: Poisson ratio of film and substrate
  paper_values:
    type: string
    description: path of the paper's numbers (YAML) used by the verification report
  fig3:
    type: object
    additionalProperties: false
    required: [growth_ratio, mu_ratio]
    properties:
      growth_ratio: {type: number, minimum: 0}
      mu_ratio: {$ref: "#/$defs/logrange"}
  fig4:
    type: object
    additionalProperties: false
    required: [panels]
    properties:
      panels:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratio_max, num]
          properties:
            mu_ratio: {$ref: "#/$defs/positive"}
            growth_ratio_max: {$ref: "#/$defs/positive"}
            num: {type: integer, minimum: 2, maximum: 2000}
  fig5:
    type: object
    additionalProperties: false
    required: [mu_ratio, growth_ratios, kh]
    properties:
      mu_ratio: {$ref: "#/$defs/positive"}
      growth_ratios:
        type: array
        minItems: 1
        items: {type: number, minimum: 0}
      kh:
        type: object
        additionalProperties: false
        required: [min, max, num]
        properties:
          min: {type: number, minimum: 0}
          max: {$ref: "#/$defs/positive"}
          num: {type: integer, minimum: 2, maximum: 100000}
  fig6:
    type: object
    additionalProperties: false
    required: [mu_ratio]
    properties:
      mu_ratio: {$ref: "#/$defs/logrange"}
  accuracy:
    type: object
    additionalProperties: false
    required: [mu_ratio]
    properties:
      mu_ratio: {$ref: "#/$defs/logrange"}
  fe:
    type: object
    additionalProperties: false
    required: [level, accuracy_levels, fig3_mu_ratios, fig4, fig6_mu_ratios]
    properties:
      level: {type: integer, minimum: 0, maximum: 4, description: default FE mesh level}
      accuracy_levels:
        type: array
        minItems: 2
        items: {type: integer, minimum: 0, maximum: 4}
      fig3_mu_ratios:
        type: array
        items: {$ref: "#/$defs/positive"}
      fig6_mu_ratios:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/positive"}
        description: FE super/subcritical verdicts at (1 -+ 2%) of the analytic boundary
      fig4:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratios]
          properties:
            mu_ratio: {$ref: "#/$defs/positive"}
            growth_ratios:
              type: array
              items: {type: number, minimum: 0}
  path:
    type: object
    additionalProperties: false
    required: [mesh, max_steps, max_depth, width_over_lcrw, uniform, fig7_paths, fig7_modes,
               differential]
    description: explorations (continuation + branch switching) for Figs 7 and 8
    properties:
      mesh: {type: integer, minimum: 0, maximum: 4, description: FE mesh level of the runs}
      max_steps: {type: integer, minimum: 1, maximum: 5000, description: steps per branch}
      max_depth: {type: integer, minimum: 1, maximum: 20, description: bifurcation points}
      width_over_lcrw: {$ref: "#/$defs/positive"}
      uniform:
        type: object
        additionalProperties: false
        required: [growth_ratio, mu_ratios]
        properties:
          growth_ratio: {type: number, minimum: 0}
          mu_ratios: {type: array, items: {$ref: "#/$defs/positive"}}
      fig7_paths:
        type: array
        items: {$ref: "#/$defs/positive"}
        description: stiffness ratios (among uniform.mu_ratios) whose paths Fig 7(b) shows
      fig7_modes: {$ref: "#/$defs/positive"}
      differential:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratios, analytic_growth_ratios]
          properties:
            mu_ratio: {$ref: "#/$defs/positive"}
            growth_ratios: {type: array, items: {type: number, minimum: 0}}
            analytic_growth_ratios:
              type: array
              items: {type: number, minimum: 0}
              description: above the Biot kink (analytic data, as in the paper)
  accuracy_path:
    type: object
    additionalProperties: false
    required: [mu_ratio, growth_ratio, width_over_lcrw, max_depth, levels, ds_factors]
    description: error vs run time of the path-following stage
    properties:
      mu_ratio: {$ref: "#/$defs/positive"}
      growth_ratio: {type: number, minimum: 0}
      width_over_lcrw: {$ref: "#/$defs/positive"}
      max_depth: {type: integer, minimum: 1, maximum: 6}
      levels:
        type: array
        minItems: 2
        items: {type: integer, minimum: 0, maximum: 4}
      ds_factors:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/positive"}
      level_check:
        description: phase-diagram points explored again at other mesh levels (null = none)
        oneOf:
          - type: "null"
          - type: object
            additionalProperties: false
            required: [width_over_lcrw, max_depth, points]
            properties:
              width_over_lcrw: {$ref: "#/$defs/positive"}
              max_depth: {type: integer, minimum: 1, maximum: 6}
              points:
                type: array
                minItems: 1
                items:
                  type: object
                  additionalProperties: false
                  required: [mu_ratio, growth_ratio, meshes]
                  properties:
                    mu_ratio: {$ref: "#/$defs/positive"}
                    growth_ratio: {type: number, minimum: 0}
                    meshes:
                      type: array
                      minItems: 1
                      items: {type: integer, minimum: 0, maximum: 4}
  multistability:
    type: object
    additionalProperties: false
    required: [mu_ratio, growth_ratio, widths, mesh, blocks, delta, nudge]
    description: Fig 9, stable states off the natural loading path and modal nudging
    properties:
      mu_ratio: {$ref: "#/$defs/positive"}
      growth_ratio: {type: number, minimum: 0}
      widths: {type: array, items: {$ref: "#/$defs/positive"}}
      mesh: {type: integer, minimum: 0, maximum: 4}
      blocks: {type: array, minItems: 1, items: {type: number, minimum: 1, maximum: 40}}
      layouts:
        type: array
        description: further dent layouts of the search (positions in wavelengths) for a width
        items:
          type: object
          additionalProperties: false
          required: [width, dents]
          properties:
            width: {$ref: "#/$defs/positive"}
            dents: {type: array, minItems: 1, items: {type: number, minimum: 0}}
      delta: {type: number, exclusiveMinimum: 0, maximum: 1}
      nudge: {type: array, items: {$ref: "#/$defs/positive"}}
      check_meshes:
        type: array
        items: {type: integer, minimum: 0, maximum: 4}
        description: other mesh levels on which each width's loading path is explored again
          (rule path_level_check); a finer level must reproduce whether a stable pattern follows
          doubling, a coarser one is a comparison (info)
      check_searches:
        type: array
        description: searches repeated on another mesh for some dent spacings (no nudging),
          to confirm the stability of the states they find
        items:
          type: object
          additionalProperties: false
          required: [width, blocks, mesh]
          properties:
            width: {$ref: "#/$defs/positive"}
            blocks: {type: array, minItems: 1, items: {type: number, minimum: 1, maximum: 40}}
            mesh: {type: integer, minimum: 0, maximum: 4}
            layouts:
              type: array
              items: {type: array, minItems: 1, items: {type: number, minimum: 0}}

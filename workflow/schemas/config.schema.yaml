$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of one scene of the wrinkle workflow
type: object
additionalProperties: false
required: [scene, nu, paper_values, fig3, fig4, fig5, fig6, accuracy, fe, path, accuracy_path,
           multistability]
# The number definitions (nu, mu_ratio, growth_ratio, mesh_level, count, ...) are generated from
# wrinkle.options.QUANTITIES when the config is validated (wrinkle.config), the same
# declarations the CLI's options use; the entries below are placeholders they replace.
$defs:
  nu: {type: number}
  mu_ratio: {type: number}
  growth_ratio: {type: number}
  positive: {type: number}
  mesh_level: {type: integer}
  element_degree: {type: integer}
  count: {type: integer}
  q_points: {type: integer}
  max_depth: {type: integer}
  max_steps: {type: integer}
  width_over_lcrw: {type: number}
  delta: {type: number}
  block: {type: number}
  stretch_fraction: {type: number}
  soft_modes: {type: integer}
  seed_groups: {type: integer}
  refinement_family: {type: string}
  discretisation: {type: string}
  logrange:
    type: object
    additionalProperties: false
    required: [min, max, num]
    properties:
      min: {$ref: "#/$defs/mu_ratio"}
      max: {$ref: "#/$defs/mu_ratio"}
      num: {$ref: "#/$defs/count"}
properties:
  scene:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: name of the scene; outputs go to results/<scene>/
  nu: {$ref: "#/$defs/nu"}
  paper_values:
    type: string
    description: path of the paper's numbers (YAML) used by the verification report
  fig3:
    type: object
    description: "Fig 3: eps_cr and L_crw/h_f vs mu_f/mu_s"
    additionalProperties: false
    required: [growth_ratio, mu_ratio]
    properties:
      growth_ratio: {$ref: "#/$defs/growth_ratio"}
      mu_ratio: {$ref: "#/$defs/logrange"}
  fig4:
    type: object
    description: "Fig 4: critical states vs g_s/g_f, one panel per stiffness ratio"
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
            mu_ratio: {$ref: "#/$defs/mu_ratio"}
            growth_ratio_max: {$ref: "#/$defs/growth_ratio"}
            num: {$ref: "#/$defs/count"}
  fig5:
    type: object
    description: "Fig 5: g_f(kh_f) at one stiffness ratio"
    additionalProperties: false
    required: [mu_ratio, growth_ratios, kh]
    properties:
      mu_ratio: {$ref: "#/$defs/mu_ratio"}
      growth_ratios:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/growth_ratio"}
      kh:
        type: object
        additionalProperties: false
        required: [min, max, num]
        properties:
          min: {type: number, minimum: 0}
          max: {$ref: "#/$defs/positive"}
          num: {$ref: "#/$defs/count"}
  fig6:
    type: object
    description: "Fig 6: the c1 = 0 curve and the Biot threshold over mu_f/mu_s"
    additionalProperties: false
    required: [mu_ratio]
    properties:
      mu_ratio: {$ref: "#/$defs/logrange"}
  accuracy:
    type: object
    description: asymptotic formulas against the exact solver over mu_f/mu_s
    additionalProperties: false
    required: [mu_ratio]
    properties:
      mu_ratio: {$ref: "#/$defs/logrange"}
  fe:
    type: object
    description: "the FE model: Table 2, the FE points of Figs 3, 4 and 6, its accuracy study"
    additionalProperties: false
    required: [discretisation, level, accuracy_levels, fig3_mu_ratios, fig4, fig6_mu_ratios]
    properties:
      discretisation:
        $ref: "#/$defs/discretisation"
        description: Table 2's and the FE points' discretisation (the production's, wave6p5)
      level:
        $ref: "#/$defs/mesh_level"
        description: the 16-node level of the accuracy study (accuracy_levels) that the
          summary's FE row shows, the comparison with the earlier discretisation
      accuracy_levels:
        type: array
        minItems: 2
        items: {$ref: "#/$defs/mesh_level"}
      fig3_mu_ratios:
        type: array
        items: {$ref: "#/$defs/mu_ratio"}
      fig6_mu_ratios:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/mu_ratio"}
        description: FE super/subcritical verdicts at (1 -+ 2%) of the analytic boundary
      fig4:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratios]
          properties:
            mu_ratio: {$ref: "#/$defs/mu_ratio"}
            growth_ratios:
              type: array
              items: {$ref: "#/$defs/growth_ratio"}
  path:
    type: object
    additionalProperties: false
    required: [discretisation, bar, max_steps, max_depth, width_over_lcrw, uniform, fig7_paths,
               fig7_modes, differential]
    description: explorations (continuation + branch switching) for Figs 7 and 8
    properties:
      discretisation:
        $ref: "#/$defs/discretisation"
        description: the explorations' discretisation (the production's, wave6p5, by the
          discretisation study)
      bar:
        description: the bar member (wrinkle path --bar; auto = the production's p - 1, none)
        anyOf:
          - {$ref: "#/$defs/discretisation"}
          - {enum: [auto, none]}
      max_steps: {$ref: "#/$defs/max_steps"}
      max_depth: {$ref: "#/$defs/max_depth"}
      width_over_lcrw: {$ref: "#/$defs/width_over_lcrw"}
      uniform:
        type: object
        additionalProperties: false
        required: [growth_ratio, mu_ratios]
        properties:
          growth_ratio: {$ref: "#/$defs/growth_ratio"}
          mu_ratios: {type: array, items: {$ref: "#/$defs/mu_ratio"}}
      fig7_paths:
        type: array
        items: {$ref: "#/$defs/mu_ratio"}
        description: stiffness ratios (among uniform.mu_ratios) whose paths Fig 7(b) shows
      fig7_modes: {$ref: "#/$defs/mu_ratio"}
      differential:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratios, analytic_growth_ratios]
          properties:
            mu_ratio: {$ref: "#/$defs/mu_ratio"}
            growth_ratios: {type: array, items: {$ref: "#/$defs/growth_ratio"}}
            analytic_growth_ratios:
              type: array
              items: {$ref: "#/$defs/growth_ratio"}
              description: above the Biot kink (analytic data, as in the paper)
      grid:
        type: object
        additionalProperties: false
        required: [mu_ratios, growth_ratios]
        description: >-
          explorations on the grid mu_ratios x growth_ratios (below every ratio's Biot
          threshold), drawn as phase-boundary surfaces in the 3-D diagram (empty: none)
        properties:
          mu_ratios: {type: array, items: {$ref: "#/$defs/mu_ratio"}}
          growth_ratios: {type: array, items: {$ref: "#/$defs/growth_ratio"}}
  accuracy_path:
    type: object
    additionalProperties: false
    required: [mu_ratio, growth_ratio, width_over_lcrw, max_depth, levels, ds_factors]
    description: error vs run time of the path-following stage
    properties:
      mu_ratio: {$ref: "#/$defs/mu_ratio"}
      growth_ratio: {$ref: "#/$defs/growth_ratio"}
      width_over_lcrw: {$ref: "#/$defs/width_over_lcrw"}
      max_depth: {$ref: "#/$defs/max_depth"}
      levels:
        type: array
        minItems: 2
        items: {$ref: "#/$defs/mesh_level"}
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
              width_over_lcrw: {$ref: "#/$defs/width_over_lcrw"}
              max_depth: {$ref: "#/$defs/max_depth"}
              points:
                type: array
                minItems: 1
                items:
                  type: object
                  additionalProperties: false
                  required: [mu_ratio, growth_ratio, meshes]
                  properties:
                    mu_ratio: {$ref: "#/$defs/mu_ratio"}
                    growth_ratio: {$ref: "#/$defs/growth_ratio"}
                    meshes:
                      type: array
                      minItems: 1
                      items: {$ref: "#/$defs/mesh_level"}
  bloch:
    type: object
    additionalProperties: false
    required: [points, q_points]
    description: the Bloch-Floquet reference of the infinite bilayer (rule bloch_point, figure
      bloch); an empty list of points leaves it out of the scene
    properties:
      points:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratio]
          properties:
            mu_ratio: {$ref: "#/$defs/mu_ratio"}
            growth_ratio: {$ref: "#/$defs/growth_ratio"}
            fe_degrees_elsewhere:
              type: array
              description: this point's element degrees beside p = 3 at the widths not in
                fe_degree_widths, in place of bloch.fe_degrees_elsewhere (a fourth degree
                where the three-member bar is too wide to decide)
              items: {$ref: "#/$defs/element_degree"}
      q_points: {$ref: "#/$defs/q_points"}
      fe_widths:
        type: array
        description: widths L / L_crw at which the FE model's first loss of stability is
          compared with the Bloch map (rule bloch_fe)
        items: {$ref: "#/$defs/width_over_lcrw"}
      fe_meshes:
        type: array
        description: discretisations of that comparison, 16-node mesh levels (the coarsest
          carries the p family of fe_degrees; without one, the two finest give the FE error
          bar) or catalogue labels (the production's with its bar member's bar)
        items:
          oneOf:
            - {$ref: "#/$defs/mesh_level"}
            - {$ref: "#/$defs/discretisation"}
      fe_degrees:
        type: array
        description: element degrees beside p = 3 on the coarsest of fe_meshes (the three
          highest form the p-family with its extrapolation and error bar, a fourth checks the
          lower triple's bar), at the widths fe_degree_widths
        items: {$ref: "#/$defs/element_degree"}
      fe_degree_widths:
        type: array
        description: the widths (of fe_widths) that get the p-family
        items: {$ref: "#/$defs/width_over_lcrw"}
      fe_degrees_elsewhere:
        type: array
        description: element degrees beside p = 3 at the other widths of fe_widths (4, 5 there
          make the p-family 3, 4, 5 without a fourth degree)
        items: {$ref: "#/$defs/element_degree"}
  convergence:
    type: object
    additionalProperties: false
    required: [points, families]
    description: FE refinement families at decisive points (rule convergence_point; the target
      convergence builds them all, the default target those in the report, see in_report)
    properties:
      points:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratio, width]
          properties:
            mu_ratio: {$ref: "#/$defs/mu_ratio"}
            growth_ratio: {$ref: "#/$defs/growth_ratio"}
            width: {$ref: "#/$defs/width_over_lcrw"}
      families:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/refinement_family"}
      on_demand_families:
        type: array
        description: further families at the same points, built by the target convergence
          only (snakemake -c2 convergence), not by the default target
        items: {$ref: "#/$defs/refinement_family"}
      max_depth: {$ref: "#/$defs/max_depth"}
      in_report:
        type: boolean
        description: the p families feed the verification report (their two finest members
          decide the verdicts at their points), so the default target builds them
      on_demand_in_report:
        type: boolean
        description: the on-demand families feed the verification report too (p6, the p
          family's bar checked one degree up; film, wave, depth, their error budget against
          the p family), so the default target builds them (about an hour more on 2 cores)
  discretisation:
    type: object
    additionalProperties: false
    required: [points, families, reference, target]
    description: post-critical error against run time over the refinement families' members
      at decisive points, and the cheapest discretisation within the target (target
      discretisation, on demand; rule discretisation_data)
    properties:
      points:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [mu_ratio, growth_ratio, width]
          properties:
            mu_ratio: {$ref: "#/$defs/mu_ratio"}
            growth_ratio: {$ref: "#/$defs/growth_ratio"}
            width: {$ref: "#/$defs/width_over_lcrw"}
      families:
        type: array
        minItems: 1
        description: the candidates' families (every member is a candidate)
        items: {$ref: "#/$defs/refinement_family"}
      reference:
        $ref: "#/$defs/refinement_family"
        description: the family whose extrapolated values the candidates are measured against
      target:
        $ref: "#/$defs/positive"
        description: relative error bar (error plus the reference's bar) to choose within
      bar_family:
        $ref: "#/$defs/refinement_family"
        description: a family p - 1, p, p + 1 on one mesh (among the families) whose
          per-point bars (one degree down; its own extrapolation's) are checked against the
          reference
  multistability:
    type: object
    additionalProperties: false
    required: [mu_ratio, growth_ratio, widths, discretisation, method, blocks, delta, nudge]
    description: Fig 9, stable states off the natural loading path and modal nudging
    properties:
      mu_ratio: {$ref: "#/$defs/mu_ratio"}
      growth_ratio: {$ref: "#/$defs/growth_ratio"}
      widths: {type: array, items: {$ref: "#/$defs/width_over_lcrw"}}
      discretisation:
        $ref: "#/$defs/discretisation"
        description: the searches' discretisation (the production's, wave6p5; 4p3 is the 16-node
          level 4 of earlier scenes)
      bar:
        type: string
        enum: [auto, none]
        description: "auto: every state the searches keep followed on the bar family (the
          production and its bar member, p - 1 on its mesh), both ends of its stable range with
          a relative bar; none: no bars"
      blocks: {type: array, minItems: 1, items: {$ref: "#/$defs/block"}}
      layouts:
        type: array
        description: further dent layouts of the search (positions in wavelengths) for a width
        items:
          type: object
          additionalProperties: false
          required: [width, dents]
          properties:
            width: {$ref: "#/$defs/width_over_lcrw"}
            dents: {type: array, minItems: 1, items: {type: number, minimum: 0}}
      method:
        type: string
        enum: [homotopy, deflation, both]
        description: the search for stable states off the loading path, imperfection homotopy
          of the dent layouts, deflated Newton (no layout), or both side by side
      deflation_at:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/stretch_fraction"}
        description: growths of the deflated searches, as fractions of the observable path's
          last stable stretch from its start (0.5 is g*; above 1, beyond its end)
      deflation_modes: {$ref: "#/$defs/soft_modes"}
      deflation_parts:
        $ref: "#/$defs/seed_groups"
        description: jobs the deflated searches' seeds are dealt over (round robin, each part
          deflating its own finds; the merge marks a state equal to an earlier part's)
      delta: {$ref: "#/$defs/delta"}
      nudge: {type: array, items: {$ref: "#/$defs/delta"}}
      families:
        type: array
        items: {$ref: "#/$defs/refinement_family"}
        description: refinement families at each width (wrinkle convergence --tie-states), the
          stable range of every state a tie's other child meets with an error bar on both ends;
          built by the target convergence, in the report (so the default target) with
          convergence.on_demand_in_report
      check_meshes:
        type: array
        items:
          oneOf:
            - {$ref: "#/$defs/mesh_level"}
            - {$ref: "#/$defs/discretisation"}
        description: other discretisations (a 16-node mesh level or a catalogue label) on which
          each width's loading path is explored again (rule path_level_check); the bar member's
          pairs with the scene's, a finer one must reproduce whether a stable pattern follows
          doubling, a coarser one without a finer one leaves it unresolved
      check_deflation:
        type: array
        items: {$ref: "#/$defs/mesh_level"}
        description: other mesh levels on which each width's deflated search is repeated (no
          homotopy, no nudging), to confirm the states it finds
      check_searches:
        type: array
        description: searches repeated on another mesh for some dent spacings (no nudging),
          to confirm the stability of the states they find
        items:
          type: object
          additionalProperties: false
          required: [width, blocks, mesh]
          properties:
            width: {$ref: "#/$defs/width_over_lcrw"}
            blocks: {type: array, minItems: 1, items: {$ref: "#/$defs/block"}}
            mesh: {$ref: "#/$defs/mesh_level"}
            layouts:
              type: array
              items: {type: array, minItems: 1, items: {type: number, minimum: 0}}

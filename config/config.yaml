# The paper scene: every figure and table built so far, at the paper's parameters.
scene: paper
nu: 0.49                      # Poisson ratio of film and substrate (Table 1)
paper_values: reference/paper_values.yaml
fig3:                         # eps_cr and L_crw/h_f vs mu_f/mu_s, uniform growth
  growth_ratio: 1.0
  mu_ratio: {min: 1.01, max: 50.0, num: 80}
fig4:                         # critical states vs g_s/g_f (Biot thresholds 2.063, 6.059, 20.75)
  panels:
    - {mu_ratio: 2.5, growth_ratio_max: 3.0, num: 61}
    - {mu_ratio: 10.0, growth_ratio_max: 8.0, num: 81}
    - {mu_ratio: 50.0, growth_ratio_max: 25.0, num: 101}
fig5:                         # g_f(kh_f) at mu_f/mu_s = 2.5
  mu_ratio: 2.5
  growth_ratios: [2.0, 2.065, 2.2, 3.0]
  kh: {min: 0.01, max: 3.0, num: 200}
fig6:                         # c1 = 0 curve and Biot threshold over mu_f/mu_s (log axis)
  mu_ratio: {min: 1.5, max: 50.0, num: 40}
accuracy:                     # asymptotic vs exact over mu_f/mu_s
  mu_ratio: {min: 1.5, max: 1000.0, num: 24}
fe:                           # FE model (Table 2, FE points of Figs 3 and 4)
  discretisation: wave6p5     # the production's; the 16-node ladder is the accuracy study's
  level: 3                    # the accuracy study's 16-node level the summary compares
  accuracy_levels: [0, 1, 2, 3, 4]
  fig6_mu_ratios: [1.5, 2.0, 2.5, 3.5, 5.0, 6.31, 8.0, 10.0]  # FE verdicts (L = 0.5 L_crw)
  fig3_mu_ratios: [1.5, 2.0, 2.5, 3.0, 5.0, 10.0, 20.0, 50.0]
  fig4:                       # up to the Biot threshold of each panel
    - {mu_ratio: 2.5, growth_ratios: [0.0, 0.5, 1.0, 1.5, 2.0]}
    - {mu_ratio: 10.0, growth_ratios: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}
    - {mu_ratio: 50.0, growth_ratios: [0.0, 5.0, 10.0, 15.0, 20.0]}
path:                         # explorations, L = 4 L_crw, depth 30 L_crw (Figs 7, 8)
  discretisation: wave6p5     # p = 5, 6 elements per wavelength, 2 film rows: the discretisation
                              # study's choice (docs/results/studies/discretisation)
  bar: auto                   # every exploration once more on p = 4 (same mesh): its error bars
  max_steps: 150              # per branch
  max_depth: 6                # bifurcation points switched at (observable path + to the crease)
  width_over_lcrw: 4
  uniform:                    # Fig 7(a): dense enough to place 1.753, 2.5 and 16
    growth_ratio: 1.0
    mu_ratios: [1.5, 1.75, 1.8, 2.0, 2.25, 2.75, 3.5, 5.0, 10.0, 14.0, 18.0, 30.0, 50.0]
  fig7_paths: [1.5, 2.0, 10.0, 50.0]
  fig7_modes: 10.0
  differential:               # Fig 8: FE up to the Biot kink, analytic above it
    - {mu_ratio: 10.0, growth_ratios: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0],
       analytic_growth_ratios: [6.5, 7.0, 8.0]}
    - {mu_ratio: 2.5, growth_ratios: [0.0, 0.5, 1.0, 1.5, 2.0],
       analytic_growth_ratios: [2.2, 2.5, 3.0]}
  grid:                       # the 3-D diagram's boundary surfaces: an exploration per point of
    mu_ratios: []             # mu_ratios x growth_ratios (none here: config/scenes/dense.yaml)
    growth_ratios: []
accuracy_path:                # path-following error vs mesh level and step size (run time)
  mu_ratio: 10.0
  growth_ratio: 1.0
  width_over_lcrw: 2          # B1 sinusoidal (2 waves) and B2 period doubling
  max_depth: 2
  levels: [1, 2, 3, 4]
  ds_factors: [0.5, 1.0, 2.0]
  level_check: null           # (16-node levels again at phase-diagram points: each exploration
                              # carries its own bar now, path.bar; the 16-node ladder's verdicts
                              # are the p family's members, `snakemake -c2 convergence`)
bloch:                        # infinite bilayer: Bloch-Floquet stability of the periodic wrinkle
  points:                     # (mu_f/mu_s, r_g): B2 with its refinement study + the map g_f(q)
    - {mu_ratio: 2.5, growth_ratio: 1.0}
    - {mu_ratio: 10.0, growth_ratio: 1.0}
    - {mu_ratio: 50.0, growth_ratio: 1.0}
    - {mu_ratio: 10.0, growth_ratio: 2.5}
  q_points: 16                # q/k = j/32, j = 1..16 (32: benchmarks/bench_bloch.py)
  fe_widths: [2, 4]           # the FE model's first loss of stability at L = 2, 4 L_crw
  fe_meshes: [wave6p5]        # on the production discretisation with its bar (rule bloch_fe; at
                              # the explorations' width their own runs), against the Bloch map
  fe_degrees: []              # (16-node level K with degrees: a p family on level K, on demand)
  fe_degree_widths: [2]       # at L = 2 L_crw (admits q = k/2 and k/4)
  fe_degrees_elsewhere: []
convergence:                  # FE refinement families (`snakemake -c2 convergence`: all of them)
  points:                     # at Fig 7's decisive points (wrinkle convergence)
    - {mu_ratio: 2.75, growth_ratio: 1.0, width: 4}   # stable period doubling: (2.75, 3.5]
    - {mu_ratio: 3.5, growth_ratio: 1.0, width: 4}    # stable after doubling: (3.5, 5]
    - {mu_ratio: 5.0, growth_ratio: 1.0, width: 4}
    - {mu_ratio: 10.0, growth_ratio: 0.0, width: 4}   # Fig 8: after doubling from r_g (0, 0.5]
    - {mu_ratio: 10.0, growth_ratio: 2.0, width: 4}   # ... to (2, 2.5]
    - {mu_ratio: 10.0, growth_ratio: 2.5, width: 4}
  families: [p]               # p = 3, 4, 5 on level 3 (also: h, p6, film, wave, depth)
  on_demand_families: [p6, film, wave, depth]  # `snakemake -c2 convergence` only: p = 4-6,
                              # film rows, elements per wavelength, substrate rows at p = 4
  max_depth: 4                # observable bifurcation points switched at (B3: after doubling)
  in_report: false            # the p families (`snakemake -c2 convergence`) decided the report's
                              # verdicts there before every exploration had its own bar; now on
                              # demand (paper-on-demand.yaml: in the report)
  on_demand_in_report: false  # true: the on-demand families as report rows (p6's check of
                              # the p bar, the error budget); the default target then builds
                              # them (about an hour more)
discretisation:               # post-critical error against run time (`snakemake -c2 discretisation`,
                              # on demand): every member of the families at the points against
                              # the reference family's extrapolation; the cheapest within target
  points:
    - {mu_ratio: 10.0, growth_ratio: 1.0, width: 4}   # uniform growth, stiff film
    - {mu_ratio: 2.75, growth_ratio: 1.0, width: 4}   # uniform growth, soft film
    - {mu_ratio: 10.0, growth_ratio: 2.5, width: 5}   # differential growth by the Biot kink;
                              # Fig 9's states (the ties' other children, --tie-states)
  families: [h, p4h, p5h, p5wave, p, w6p]
  reference: p6               # p = 4, 5, 6 on level 3
  target: 0.001
  bar_family: w6p             # p = 4, 5, 6 at 6 per wavelength: the chosen's per-point bars,
                              # checked against the reference
multistability:               # Fig 9: stable states off the loading path + modal nudging
  mu_ratio: 10.0
  growth_ratio: 2.5
  widths: [5, 6, 7]           # L / L_crw
  discretisation: wave6p5     # the searches' (the production's: wrinkle.fe.families.PRODUCTION)
  bar: auto                   # every state they keep followed on the bar family (p = 4, 5 on the
                              # production's mesh): both ends of its stable range with a bar
  method: both                # search: homotopy (dent layouts), deflation (none), both side by side
  deflation_at: [0.5]         # deflated searches at g* (fractions of the last stable stretch)
  deflation_modes: 4          # seeds: the observable state +- along its 4 softest eigenvectors
  deflation_parts: 1          # jobs its 32 seeds are dealt over (each deflates its own finds)
  blocks: [3, 4, 5]           # search: dents every n wavelengths (+ one per model, n = L/L_crw)
  layouts:                    # search: further dent layouts (positions in wavelengths) per width
    - {width: 7, dents: [0, 4, 7]}   # the paper's adjacent quadrupling + tripling blocks
  delta: 0.01                 # search: dent traction / mu_s
  nudge: [0.002, 0.005]       # nudging check: smaller dent tractions / mu_s (ascending, up to the
                              # first that lands; landing is not monotone in the size)
  families: [p]               # at each width, the states the ties' other children meet (B1's
                              # shifted copy, B2's other child) from their onset to their loss of
                              # stability, p = 3, 4, 5 on level 3 (`snakemake -c2 convergence`; in
                              # the report with convergence.on_demand_in_report)
  check_meshes: [wave6p4]     # each width's loading path again on the bar member (rule
                              # path_level_check; a mesh level K or a discretisation): with the
                              # production's, the pair that decides the loading path's patterns
  # the searches again on level 3 (coarser than `mesh`: a note "level 3: also found" on the
  # search rows, no status) are on demand, config/scenes/paper-on-demand.yaml: the states'
  # p chain there (families, `search-states`) is the finer evidence; 775 s of job time
  check_deflation: []         # each width's deflated search again on these levels
  check_searches: []          # dent layouts again on another level

# Quick scene (CI): the same figures on coarse grids; merged over config/config.yaml.
scene: quick
fig3:
  growth_ratio: 1.0
  mu_ratio: {min: 1.01, max: 50.0, num: 16}
fig4:
  panels:
    - {mu_ratio: 2.5, growth_ratio_max: 3.0, num: 13}
    - {mu_ratio: 10.0, growth_ratio_max: 8.0, num: 17}
fig5:
  mu_ratio: 2.5
  growth_ratios: [2.0, 2.2, 3.0]
  kh: {min: 0.01, max: 3.0, num: 60}
fig6:
  mu_ratio: {min: 1.5, max: 50.0, num: 8}
accuracy:
  mu_ratio: {min: 1.5, max: 1000.0, num: 10}
fe:
  level: 3
  accuracy_levels: [0, 1, 2, 3]
  fig6_mu_ratios: [2.5, 6.31]
  fig3_mu_ratios: [2.5, 10.0]
  fig4:
    - {mu_ratio: 10.0, growth_ratios: [0.0, 3.0]}
path:                         # the explorations take minutes each: paper scene only
  uniform: {growth_ratio: 1.0, mu_ratios: []}
  fig7_paths: []
  differential: []
accuracy_path:                # one wave: B1 sinusoidal, B2 period doubling
  mu_ratio: 10.0
  growth_ratio: 1.0
  width_over_lcrw: 1
  max_depth: 2
  levels: [1, 2]
  ds_factors: [1.0, 2.0]
  level_check: null          # paper scene only
bloch:                        # one point, a coarse q grid
  points:
    - {mu_ratio: 10.0, growth_ratio: 1.0}
  q_points: 4
  fe_widths: []               # paper scene only
  fe_meshes: []
multistability:               # paper scene only
  widths: []
  check_meshes: []
  check_searches: []
  check_deflation: []
convergence:                  # paper scene only
  points: []

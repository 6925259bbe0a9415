# Stage B' of book/campaigns/rolling_scale_round3.md at s = 0.05: UC1-cyclic at quick scale on the UC1 sample
# at the rule's mu_prep 0.2446 (written by liqdem.studies.rolling_scale.stage_b_specs from
# rolling_scale_map_weak.nc, rolling_scale_map.nc and rolling_scale_map_dense.nc).  3 cases.
# Run: liqdem campaign book/campaigns/rolling_scale_cyclic_s0p05.yaml --workers 2   (resumable)
name: rolling_scale_cyclic_s0p05
out: ../../data/beyond/rolling_scale_cyclic_s0p05
samples: ../../data/beyond/samples
grid:
  test: [UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  mu_prep: [0.2446]
  rolling_limit_scale: [0.05]
overrides:
  dt_fraction: 0.2          # the step of stage A

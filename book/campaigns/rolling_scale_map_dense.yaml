# Issue 32, an addition to stage A of book/campaigns/rolling_scale.md (recorded there): at s = 0.6 and 1.0 the
# UC1 target e at quick scale (0.7846, the default's calibration record) lies denser than the map's densest
# samples (mu_prep 0.16: seed-mean e 0.7873 and 0.7868), and the rule does not extrapolate.  Preparations at
# mu_prep 0.11, seeds 1-3, so that stage B's UC1 mu_prep is interpolated in a bracket, as for s = 0.25 and 0.4.
# 6 preparations, about 10 min on 2 workers.
# Run: liqdem campaign book/campaigns/rolling_scale_map_dense.yaml --workers 2   (resumable)
name: rolling_scale_map_dense
out: ../../data/beyond/rolling_scale_map_dense
samples: ../../data/beyond/samples
grid:
  test: [UC1]
  seed: [1, 2, 3]
  scale: [quick]
  mu_prep: [0.11]
  rolling_limit_scale: [0.6, 1.0]
overrides:
  dt_fraction: 0.2          # the step of stage A
  prepare_only: true

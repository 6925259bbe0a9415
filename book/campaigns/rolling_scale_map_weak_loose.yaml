# The prepare-only addition of stage A' (book/campaigns/rolling_scale_round3.md): at s = 0.05 and 0.1 the
# UC2 and UC3 target e at quick scale (0.8262 and 0.8358, the default's calibration record) lie looser than
# the sweep's loosest samples (mu_prep 0.31: seed-mean e 0.8019 and 0.8191), and the rule does not
# extrapolate.  The plan named mu_prep 0.36, which the knob refuses (mu_prep <= 0.32, the test's friction:
# the preparation only lowers it); so the addition is at the knob's limit, 0.32, seeds 1-3.  6 preparations.
# Run: liqdem campaign book/campaigns/rolling_scale_map_weak_loose.yaml --workers 2   (resumable)
name: rolling_scale_map_weak_loose
out: ../../data/beyond/rolling_scale_map_weak_loose
samples: ../../data/beyond/samples
grid:
  test: [UC3]
  seed: [1, 2, 3]
  scale: [quick]
  mu_prep: [0.32]
  rolling_limit_scale: [0.05, 0.1]
overrides:
  dt_fraction: 0.2          # the step of stage A
  prepare_only: true

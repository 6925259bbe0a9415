# Stage A' of book/campaigns/rolling_scale_round3.md (the plan and the rule, committed before this runs):
# the rolling limit's factor s below round 2's map, at s = 0.05 and 0.1.  UC3 at quick scale on samples of
# round 2's four mu_prep values, seeds 1-3, walls / contact_radius / ri_rj with the calibrated cloud of today's
# default.  24 cases, about 45 min on 2 workers.
# Run: liqdem campaign book/campaigns/rolling_scale_map_weak.yaml --workers 2   (resumable)
name: rolling_scale_map_weak
out: ../../data/beyond/rolling_scale_map_weak
samples: ../../data/beyond/samples
grid:
  test: [UC3]
  seed: [1, 2, 3]
  scale: [quick]
  mu_prep: [0.16, 0.21, 0.26, 0.31]
  rolling_limit_scale: [0.05, 0.1]
overrides:
  dt_fraction: 0.2          # the step of round 2's map (rolling_scale_round3.md, rule step 5)

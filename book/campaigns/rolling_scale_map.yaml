# Issue 32, stage A of book/campaigns/rolling_scale.md (the plan and the rule, committed before this runs):
# the rolling limit's factor s at quick scale.  UC3 (the loading of all three monotonic tests) on samples of
# four mu_prep values, four s, seeds 1-3, walls / contact_radius / ri_rj with the calibrated cloud of today's
# default: the flow boundary in the interior e per s, and the mu_prep that gives each sample the paper's e.
# 48 cases, about 1.5 h on 2 workers at 0.2 of the stable step.
# Run: liqdem campaign book/campaigns/rolling_scale_map.yaml --workers 2   (resumable)
name: rolling_scale_map
out: ../../data/beyond/rolling_scale_map
samples: ../../data/beyond/samples
grid:
  test: [UC3]
  seed: [1, 2, 3]
  scale: [quick]
  mu_prep: [0.16, 0.21, 0.26, 0.31]
  rolling_limit_scale: [0.25, 0.4, 0.6, 1.0]
overrides:
  dt_fraction: 0.2          # the step item 0 of issue 32 picks (rolling_scale.md, "The step")

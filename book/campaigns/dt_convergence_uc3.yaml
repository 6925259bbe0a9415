# Issue 12, the time step and UC3's response: over seeds 1-5 at quick scale UC3 flowed in 4 seeds at
# 0.2 of the stable step (size.nc) and in 2 at 0.3 (dt_convergence_size.nc), a difference of two seeds,
# more than the one that the three-seed check of dt_convergence.yaml allows.  Five more seeds at both
# factors tell a step effect from a draw.  10 cases, about 20 min on 2 workers.
# Run: liqdem campaign book/campaigns/dt_convergence_uc3.yaml --workers 2
name: dt_convergence_uc3
out: ../../data/beyond/dt_convergence_uc3
samples: ../../data/beyond/samples
grid:
  test: [UC3]
  seed: [6, 7, 8, 9, 10]
  scale: [quick]
  dt_fraction: [0.2, 0.3]
overrides:
  stage_timing: steps      # these files were made with the step-counted preparation (protocol 2)

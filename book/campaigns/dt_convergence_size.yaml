# Issue 12, the time step beyond the check of dt_convergence.yaml: UC1, UC2 and UC3 at ci scale (1000
# particles) and quick scale (4000) for seeds 1-5 in the default configuration with the step at 0.3 of
# the stable step (tried as a default on 2026-12-18).  Its counterpart at 0.2, the default and the step of the committed
# files, is the size check (size_ci.yaml at ci, robustness.yaml at quick: size.nc), the same grid and
# configuration.  The claims at ci scale are single draws; this shows how often each monotonic claim
# holds, and which response each test shows, at either step (make test asserts the claims on seed 1).
# 30 cases, about 45 min on 2 workers.  python -m liqdem.ensemble --only dt_convergence_size writes
# book/data/beyond/dt_convergence_size.nc from it.
# Run: liqdem campaign book/campaigns/dt_convergence_size.yaml --workers 2
name: dt_convergence_size
out: ../../data/beyond/dt_convergence_size
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3]
  seed: [1, 2, 3, 4, 5]
  scale: [ci, quick]
  dt_fraction: [0.3]
overrides:
  stage_timing: steps      # these files were made with the step-counted preparation (protocol 2)

# Issue 12, the time step at ci scale: UC1, UC2 and UC3 at ci scale (1000 particles) for seeds 1-5 in the
# default configuration with the step at 0.3 of the stable step (the default since 2026-12-18): the size
# campaign (size_ci.yaml) is the same grid at 0.2, the step of the committed files.  The claims at ci
# scale are single draws; this shows how often each monotonic claim holds at either step (make test
# asserts them on seed 1).  15 cases, about 10 min on 2 workers.  python -m liqdem.ensemble --only
# dt_convergence_ci writes book/data/beyond/dt_convergence_ci.nc from it.
# Run: liqdem campaign book/campaigns/dt_convergence_ci.yaml --workers 2
name: dt_convergence_ci
out: ../../data/beyond/dt_convergence_ci
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3]
  seed: [1, 2, 3, 4, 5]
  scale: [ci]
  dt_fraction: [0.3]

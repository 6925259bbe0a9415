# Issue 12, lead 5: is a larger time step safe?  UC3 and UC1-cyclic at quick scale with the step at
# 0.2 (today), 0.3 and 0.4 of the stable step of the stiffest mode, seeds 1-3, the model-form study's
# preparation (the paper's mu_prep, cloud 0.45, periodic, contact_radius).  Same response within the
# seed scatter -> the larger factor is time to solution for free.  18 cases.
# Run: liqdem campaign book/campaigns/dt_convergence.yaml --workers 2   (resumable: rerun to continue)
name: dt_convergence
out: ../../data/beyond/dt_convergence
samples: ../../data/beyond/samples
grid:
  test: [UC3, UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  dt_fraction: [0.2, 0.3, 0.4]
overrides:
  mu_prep_source: paper
  initial_solid_fraction: 0.45

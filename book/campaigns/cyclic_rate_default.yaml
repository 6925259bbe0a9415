# Issue 11, item 4, in the book's default configuration: is N_L of UC1-cyclic independent of the
# loading rate where it matters for the headline number?  The robustness campaign's UC1-cyclic cases
# (walls, contact_radius, calibrated mu_prep, seeds 1-3, quick, the same samples) with the
# inertial-number cap halved (1e-3 -> 5e-4).  Compare with book/data/beyond/robustness.nc.
# 3 cases, about 1.5 h on 2 cores.
# Run: liqdem campaign book/campaigns/cyclic_rate_default.yaml --workers 2   (resumable: rerun to continue)
name: cyclic_rate_default
out: ../../data/beyond/cyclic_rate_default
samples: ../../data/beyond/samples
grid:
  test: [UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
overrides:
  cyclic_inertial_number: 0.0005

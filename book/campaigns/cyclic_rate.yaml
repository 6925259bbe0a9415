# Issue 11, item 4: is N_L of UC1-cyclic independent of the loading rate?  The same cases as the
# model-form study's UC1-cyclic rows (contact_radius reading, both boundaries, seeds 1-3, quick,
# the paper's mu_prep, the same samples) with the inertial-number cap halved (1e-3 -> 5e-4).
# Compare with book/data/beyond/model_form_contact_radius.nc.  6 cases, about an hour on 2 cores.
# Run: liqdem campaign book/campaigns/cyclic_rate.yaml --workers 2   (resumable: rerun to continue)
name: cyclic_rate
out: ../../data/beyond/cyclic_rate
samples: ../../data/beyond/samples
grid:
  test: [UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  boundary: [periodic, walls]
  lever_arm: [contact_radius]
overrides:
  mu_prep_source: paper
  initial_solid_fraction: 0.45
  cyclic_inertial_number: 0.0005

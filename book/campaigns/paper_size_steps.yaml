# Issue 23, stage 1 (book/campaigns/paper_size.md): the fixed 4000-step rearrangement (the protocol before
# issue 23) beside the rearrangement to rest, at phi0 = 0.4, quick scale, UC1 and UC3, seeds 1-3.
# Preparations only.  Run: liqdem campaign book/campaigns/paper_size_steps.yaml --workers 2
name: paper_size_steps
out: ../../data/beyond/paper_size_steps
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC3]
  seed: [1, 2, 3]
  scale: [quick]
overrides:
  boundary: walls
  lever_arm: contact_radius
  rolling_radius: ri_rj
  mu_prep_source: paper
  rearrangement: steps
  initial_solid_fraction: 0.4
  prepare_only: true

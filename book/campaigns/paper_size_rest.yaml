# Issue 23, stage 1 (book/campaigns/paper_size.md): what the rest criterion of the friction-free
# rearrangement does to e: rms speed at most 0.25 or 4 times the walls' top speed, beside 1 in
# paper_size_phi0.yaml, at phi0 = 0.4, quick scale, UC1 and UC3, seeds 1-3.  Preparations only.
# Run: liqdem campaign book/campaigns/paper_size_rest.yaml --workers 2
name: paper_size_rest
out: ../../data/beyond/paper_size_rest
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC3]
  seed: [1, 2, 3]
  scale: [quick]
  rest_speed_ratio: [0.25, 4.0]
overrides:
  boundary: walls
  lever_arm: contact_radius
  rolling_radius: ri_rj
  mu_prep_source: paper
  rearrangement: rest
  initial_solid_fraction: 0.4
  prepare_only: true

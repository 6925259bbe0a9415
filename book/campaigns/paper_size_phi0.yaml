# Issue 23, stage 1 (book/campaigns/paper_size.md): the solid fraction of the initial cloud, phi0, against
# the void ratio (global, interior, shell profile) and the monotonic responses, at quick scale, in the
# paper's preparation as stated (its mu_prep, rearrangement to rest), today's rolling reading.
# 36 samples and 36 tests, about 5 core-hours.
# Run: liqdem campaign book/campaigns/paper_size_phi0.yaml --workers 2   (resumable: rerun to continue)
name: paper_size_phi0
out: ../../data/beyond/paper_size_phi0
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3]
  seed: [1, 2, 3]
  scale: [quick]
  initial_solid_fraction: [0.3, 0.4, 0.5, 0.6]
overrides:
  boundary: walls
  lever_arm: contact_radius
  rolling_radius: ri_rj
  mu_prep_source: paper
  rearrangement: rest

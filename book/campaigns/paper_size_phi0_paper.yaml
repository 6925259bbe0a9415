# Issue 23, stage 1b (book/campaigns/paper_size.md): the phi0 curve at the paper's size (13 528 particles) for
# today's reading, preparations only, seed 1: the size offset of the global and the interior void ratio and the
# profile from the walls inward, beside the quick-scale curve of paper_size_phi0.yaml.
# Run: liqdem campaign book/campaigns/paper_size_phi0_paper.yaml --workers 2
name: paper_size_phi0_paper
out: ../../data/beyond/paper_size_phi0_paper
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC3]
  seed: [1]
  scale: [paper]
  initial_solid_fraction: [0.3, 0.45, 0.6]
overrides:
  boundary: walls
  lever_arm: contact_radius
  rolling_radius: ri_rj
  mu_prep_source: paper
  rearrangement: rest
  prepare_only: true

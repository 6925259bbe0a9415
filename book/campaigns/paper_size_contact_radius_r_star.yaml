# Issue 23, stage 2a (book/campaigns/paper_size.md): the reading lever arm = contact_radius, k_r radius = r_star beside today's
# (paper_size_phi0.yaml), in the paper's preparation as stated, at two cloud solid fractions, quick scale,
# seeds 1-3, the three monotonic tests.  The cyclic test follows for the rows the rule keeps.
# Run: liqdem campaign book/campaigns/paper_size_contact_radius_r_star.yaml --workers 2   (resumable: rerun to continue)
name: paper_size_contact_radius_r_star
out: ../../data/beyond/paper_size_contact_radius_r_star
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3]
  seed: [1, 2, 3]
  scale: [quick]
  initial_solid_fraction: [0.4, 0.6]
overrides:
  boundary: walls
  lever_arm: contact_radius
  rolling_radius: r_star
  mu_prep_source: paper
  rearrangement: rest

# Issue 23, stage 3 as recorded in book/campaigns/paper_size.md (addendum 3 of 2026-12-21, after the
# screen's ranking): the reading lever_arm contact_radius / rolling_radius r_star at phi0 0.6, ranked among the first two
# at quick scale, at the paper's size (13 528 particles), seeds 1-3, the paper's
# preparation as stated (its mu_prep, the rearrangement run to rest). Addendum 4 (2026-12-22) prunes, by the
# quick-scale evidence, what cannot meet its target at the paper's size: here UC3 and UC1-cyclic.
# Run: liqdem campaign book/campaigns/paper_size_stage3_contact_radius_r_star.yaml --workers 2   (resumable)
name: paper_size_stage3_contact_radius_r_star
out: ../../data/beyond/paper_size_stage3_contact_radius_r_star
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2]        # addendum 4 prunes UC3 and UC1-cyclic (paper_size.md)
  seed: [1, 2, 3]
  scale: [paper]
  initial_solid_fraction: [0.6]
overrides:
  boundary: walls
  lever_arm: contact_radius
  rolling_radius: r_star
  mu_prep_source: paper
  rearrangement: rest

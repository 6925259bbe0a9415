# Issue 23, stage 2 as recorded in book/campaigns/paper_size.md (addendum of 2026-12-20, after stage 1b): the
# screen's tie-break, UC1-cyclic at quick scale for the reading radius / ri_rj at the phi0 of its map nearest
# its calibrated value, seeds 1-3, on the samples of the map (shared folder).
# Run: liqdem campaign book/campaigns/paper_size_screen_radius_ri_rj.yaml --workers 2
name: paper_size_screen_radius_ri_rj
out: ../../data/beyond/paper_size_screen_radius_ri_rj
samples: ../../data/beyond/samples
grid:
  test: [UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  initial_solid_fraction: [0.6]
overrides:
  boundary: walls
  lever_arm: radius
  rolling_radius: ri_rj
  mu_prep_source: paper
  rearrangement: rest

# The model-form study of issue 11, rolling reading "contact_radius": boundary x seed x test at quick scale,
# the paper's mu_prep (0.12 / 0.18 / 0.20), no tuning.  One spec per reading so that each part can be
# run (and its combined file kept in book/data/beyond/) on its own: 4 tests x 3 seeds x 2 boundaries
# = 24 cases, about 1.5 core-hours.  The three parts make the model chapter's study table.
# Run: liqdem campaign book/campaigns/model_form_contact_radius.yaml --workers 2   (resumable: rerun to continue)
name: model_form_contact_radius
out: ../../data/beyond/model_form_contact_radius
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3, UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  boundary: [periodic, walls]
  lever_arm: [contact_radius]
overrides:
  mu_prep_source: paper
  initial_solid_fraction: 0.45

# The model-form study's next step (issue 11): the walled row with the fixed 12 µm rolling lever arm
# ("length"), which the void-ratio rule cannot tell from the default's contact_radius row but which
# comes closer to the paper's behaviour, with its own calibrated mu_prep
# (src/liqdem/data/calibration_quick_walls_length.json, seeds 1-3): the four tests at quick scale,
# seeds 1-3, everything else as the default.  Its samples are those of the calibration (same folder).
# 12 cases, about 1.5 core-hours.  Compare with the default's robustness campaign (seeds 1-5).
# Run: liqdem campaign book/campaigns/calibrated_length.yaml --workers 2   (resumable: rerun to continue)
name: calibrated_length
out: ../../data/beyond/calibrated_length
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3, UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  lever_arm: [length]

# Issue 12, lead 5: is a larger time step safe?  UC3 and UC1-cyclic at quick scale with the step at
# 0.2 (today), 0.3 and 0.4 of the stable step of the stiffest mode, seeds 1-3, in the book's default
# configuration (walls, contact_radius, calibrated mu_prep): the configuration a larger factor would
# apply to.  The step enters the preparation too, so every factor prepares its own samples.  The 0.2
# cases are those of the robustness campaign (same configuration): hard-link its case files into
# OUT/cases/<key>/ to skip them.  Same responses and N_L within the seed scatter -> the larger factor
# is time to solution for free.  18 cases.
# Run: liqdem campaign book/campaigns/dt_convergence.yaml --workers 2   (resumable: rerun to continue;
#      --only dt_fraction=0.4 runs the largest factor first)
name: dt_convergence
out: ../../data/beyond/dt_convergence
samples: ../../data/beyond/samples
grid:
  test: [UC3, UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  dt_fraction: [0.2, 0.3, 0.4]
overrides:
  stage_timing: steps      # these files were made with the step-counted preparation (protocol 2)

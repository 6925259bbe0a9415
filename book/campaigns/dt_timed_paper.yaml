# Issue 32, item 0 at the paper's size: UC3 and UC1-cyclic, 13 528 particles, seeds 1-3, at 0.1 and 0.05 of the
# stable step with the preparation in physical time (stage_timing: time), and at 0.2, where the timed
# preparation runs the very steps of the step-counted one (paper_size_default.nc holds those runs).  Hours
# per case at 0.05 on two cores: run 0.1 first (--only dt_fraction=0.1), resumable.
# Run: liqdem campaign book/campaigns/dt_timed_paper.yaml --workers 2
name: dt_timed_paper
out: ../../data/beyond/dt_timed_paper
samples: ../../data/beyond/samples
grid:
  test: [UC3, UC1-cyclic]
  seed: [1, 2, 3]
  scale: [paper]
  dt_fraction: [0.2, 0.1, 0.05]

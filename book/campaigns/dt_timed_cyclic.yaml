# Issue 32, item 0: UC1-cyclic at quick scale, seeds 1-3, at 0.2, 0.1 and 0.05 of the stable step, with the
# preparation in physical time (stage_timing: time); N_L and the sample's e judged by the rule of the
# time-step check (liqdem.studies.dt_check).  9 cases.
# Run: liqdem campaign book/campaigns/dt_timed_cyclic.yaml --workers 2   (resumable)
name: dt_timed_cyclic
out: ../../data/beyond/dt_timed_cyclic
samples: ../../data/beyond/samples
grid:
  test: [UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  dt_fraction: [0.2, 0.1, 0.05]

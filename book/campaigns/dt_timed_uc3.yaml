# Issue 32, item 0: is the preparation converged in the time step once its stages run for a physical time?
# UC3 at quick scale, seeds 1-10, with the step at 0.2 (the default), 0.1 and 0.05 of the stable step, in the
# default configuration, whose preparation now reads its step counts in physical time (stage_timing: time,
# liqdem.protocols.preparation.stage_steps): at 0.1 each stage runs twice the steps of 0.2.  Judged by the rule
# of the time-step check (liqdem.studies.dt_check): each mean within the reference's seed standard deviation,
# the UC3 response counts within one seed.  30 cases; 0.05 costs four times the steps of 0.2.
# Run: liqdem campaign book/campaigns/dt_timed_uc3.yaml --workers 2   (resumable; --only seed=1,2,3 first)
name: dt_timed_uc3
out: ../../data/beyond/dt_timed_uc3
samples: ../../data/beyond/samples
grid:
  test: [UC3]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  scale: [quick]
  dt_fraction: [0.2, 0.1, 0.05]

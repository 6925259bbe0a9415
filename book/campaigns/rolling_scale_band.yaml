# Issue 32, the band of book/campaigns/rolling_scale.md (rule, step 1): the exact-volume interior e (inset 2 d50)
# of the default's paper-size UC2 and UC3 samples, seeds 1-3: the very samples of paper_size_default.nc (the
# timed preparation runs the same steps at 0.2, bit for bit), whose compact file keeps only the centre-count
# interior.  Preparations only: 6 cases, about 30 min on 2 workers.
# Run: liqdem campaign book/campaigns/rolling_scale_band.yaml --workers 2   (resumable)
name: rolling_scale_band
out: ../../data/beyond/rolling_scale_band
samples: ../../data/beyond/samples
grid:
  test: [UC2, UC3]
  seed: [1, 2, 3]
  scale: [paper]
overrides:
  dt_fraction: 0.2          # the step of the committed files
  prepare_only: true

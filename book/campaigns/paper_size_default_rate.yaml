# Issue 23, stage 4 (book/campaigns/paper_size.md): the monotonic rate at the paper's size on the chosen row (the
# default, by the addendum's rule), UC3 at half the protocol's inertial number (I = 5e-4), seeds 1-3, on the
# samples of paper_size_default.yaml (shared folder); judged against UC3 of that campaign as the time-step
# check is.
# Run: liqdem campaign book/campaigns/paper_size_default_rate.yaml --workers 2   (resumable: rerun to continue)
name: paper_size_default_rate
out: ../../data/beyond/paper_size_default_rate
samples: ../../data/beyond/samples
grid:
  test: [UC3]
  seed: [1, 2, 3]
  scale: [paper]
  monotonic_inertial_number: [0.0005]

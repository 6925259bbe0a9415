# Robustness of the paper's claims: every test at quick scale (4000 particles) for five seeds.
# Run: make beyond   (or: liqdem campaign book/campaigns/robustness.yaml)
name: robustness
out: ../../data/beyond/robustness
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3, UC1-cyclic]
  seed: [1, 2, 3, 4, 5]
  scale: [quick]

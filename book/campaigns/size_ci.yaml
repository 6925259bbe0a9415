# Size check, small end: the three monotonic tests at ci scale (1000 particles) for five seeds, in the
# default configuration.  The quick points come from the robustness campaign, the paper-scale ones
# from `make data SCALE=paper`.
name: size_ci
out: ../../data/beyond/size_ci
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3]
  seed: [1, 2, 3, 4, 5]
  scale: [ci]

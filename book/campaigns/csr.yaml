# Liquefaction-resistance curve: UC1-cyclic at CSR = q_amp / (2 p0) = 0.15 ... 0.35, three seeds.
# The 60 kPa point (CSR 0.30, the paper's) comes from the robustness campaign (same samples).
# At 50 kPa none of three seeds had liquefied after 20 cycles, so the cap is 60 cycles.
name: csr
out: ../../data/beyond/csr
samples: ../../data/beyond/samples
grid:
  test: [UC1-cyclic]
  seed: [1, 2, 3]
  scale: [quick]
  q_amp_kpa: [30, 40, 45, 50, 55, 65, 70]
overrides:
  max_cycles: 60

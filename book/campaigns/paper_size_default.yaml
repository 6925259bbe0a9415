# Issue 23, item 4 (book/campaigns/paper_size.md): the default configuration at the paper's size, the four
# tests for seeds 1-3 (13 528 particles; about 0.7 hours per seed on two cores).  Whatever the default is when
# it runs: no override but the time step of the committed files.  Its compact file,
# book/data/beyond/paper_size_default.nc (python -m liqdem.studies.ensemble --only paper_size_default), is the
# paper-size column of the book's verdicts.
# Run: liqdem campaign book/campaigns/paper_size_default.yaml --workers 2   (resumable: rerun to continue)
name: paper_size_default
out: ../../data/beyond/paper_size_default
samples: ../../data/beyond/samples
grid:
  test: [UC1, UC2, UC3, UC1-cyclic]
  seed: [1, 2, 3]
  scale: [paper]

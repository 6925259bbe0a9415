# The cyclic chapter's variable sentences (book/cyclic.md): one section per cell, each entry glued under its
# key for the page's {glue:text} roles by liqdem.studies.words.glue_words. Values and case codes come from
# liqdem.studies.cyclic_book; the words are the chapter's.

setup:
  c_nl_quick: {case: quick_nl, run: "{quick_n_l} (median {quick_median}, {quick_n} seeds)", not-run: not run yet}
  c_nl_paper: {case: paper_nl, run: "{paper_n_l} (median {paper_median}, {paper_n} seeds)", not-run: not run yet}
  c_da_build_met: {case: build_met, true: met, false: not met}
  c_da_paper: {case: paper_da, run: "{paper_da_ratios}", not-run: not run yet}
  c_da_paper_met: "{paper_da_met} of {paper_da_n} seeds"
  c_liq_paper: "{paper_da_liq} of {paper_da_n} seeds"

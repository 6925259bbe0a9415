# The undrained chapter's variable sentences (book/undrained.md), glued by liqdem.studies.words.glue_words;
# the values and case codes come from liqdem.studies.monotonic.

setup:
  u_quick: {case: quick_case, run: "{quick_letters} ({quick_n} seeds)", not-run: not run yet}
  u_paper: {case: paper_case, run: "{paper_letters} ({paper_n} seeds)", not-run: not run yet}
  u_match_quick: {case: quick_decided_any, true: "{quick_match} of {quick_decided} (test, seed) cases", false: "–"}
  u_match_paper: {case: paper_decided_any, true: "{paper_match} of {paper_decided} (test, seed) cases", false: "–"}

rate:
  ps_seeds: {case: seeds_known, true: "{seeds}", false: – (not run yet)}
  ps_reading:
    case: case
    none: not run yet
    rate-free: the response does not follow the rate
    rate-dependent: the response depends on the rate

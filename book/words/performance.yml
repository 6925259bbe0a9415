# The performance chapter's variable sentences (book/performance.md): one section per cell, each entry glued
# under its key for the page's {glue:text} roles by liqdem.studies.words.glue_words. Values and case codes
# come from liqdem.studies.performance_book; the words are the chapter's.

timed:
  timed_moved:
    each: moved
    join: "; "
    empty: nothing
    item:
      case: observable
      e_UC3: UC3's e at {f} (moved {shift:+.2f} against a seed standard deviation of {sd:.2f})
      e_UC1: UC1's e at {f} (moved {shift:+.2f} against a seed standard deviation of {sd:.2f})
      n_l: the mean N_L at {f} (moved {shift:+.2f} against a seed standard deviation of {sd:.2f})
  timed_verdict:
    case: case
    converged: >-
      0.2 gives the same e, UC3 responses and N_L as both smaller steps, so the default stays 0.2 with the
      timed preparation; outside the finest step's seed scatter: {timed_moved}
    not-converged: >-
      0.2 differs from a smaller step, so by the rule of the rolling-scale plan the default's step must move
      to the largest factor found the same; outside the finest step's seed scatter: {timed_moved}
    pending: >-
      the check is not complete yet (its campaigns resume where they stopped); until it is, the default
      stays 0.2 with the timed preparation
  timed_paper: {case: paper, true: "is in `dt_timed_paper.nc`", false: has not been committed yet}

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
      e_UC3: &e3 UC3's e at {f} (moved {shift:+.3f} against a seed standard deviation of {sd:.3f})
      e_UC1: &e1 UC1's e at {f} (moved {shift:+.3f} against a seed standard deviation of {sd:.3f})
      n_l: &nl the mean N_L at {f} (moved {shift:+.2f} against a seed standard deviation of {sd:.2f})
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
  timed_paper_moved:
    each: paper_moved
    join: "; "
    empty: nothing
    item: {case: observable, e_UC3: *e3, e_UC1: *e1, n_l: *nl}
  timed_paper_judged_list:
    each: paper_judged
    join: "; "
    empty: ""
    item: {case: same, true: "{label}, the same within the seed scatter", false: "{label}, not the same"}
  timed_paper_judged: {case: paper_has_judged, true: "; judged so far: {timed_paper_judged_list}", false: ""}
  timed_paper_verdict:
    case: paper_case
    pending: its verdict waits for the cases still running (they resume where they stopped){timed_paper_judged}
    converged: >-
      0.2 gives the same e, UC3 responses and N_L as both smaller steps at the paper's size too (outside the
      finest step's seed scatter: {timed_paper_moved})
    not-converged: >-
      at the paper's size 0.2 differs from a smaller step (outside the finest step's seed scatter:
      {timed_paper_moved})
  timed_paper:
    case: paper
    false: has not been committed yet
    true: >-
      is in dt_timed_paper.nc, {paper_done} of its {paper_cases} cases finished so far (the table below:
      the seeds of the paper's size at each factor, judged by the same rule); {timed_paper_verdict}

# The variable sentences of the chapter 'Status' (book/status.md): one section per cell, each entry glued
# under its key for the page's {glue:text} roles by liqdem.studies.words.glue_words. Values and case codes
# come from liqdem.studies.status_book (and the studies it calls); the words are the chapter's.

setup:
  paper_held: {case: has_paper, true: "{n_held}", false: "–"}
  paper_seeds_text: {case: has_paper, true: "seeds {seeds}, {boundary}, lever arm {lever_arm}", false: not run yet}
  st_lacking:
    each: lacking
    join: ", "
    item: {case: n, 0: "{test} seeds none", 1: "{test} seed {span}", otherwise: "{test} seeds {span}"}
  paper_partial:
    case: has_lacking
    false: ""
    true: "; run so far: {st_lacking} (the rest of the campaign is still to run)"
  # how an ensemble file differs from today's default, one difference an item (beyond_book.mismatch_items)
  st_why_quick:
    each: quick_mismatch
    join: "; "
    item: &why
      case: kind
      unrecorded: it was made before the files recorded their configuration (an earlier default)
      mu_prep: "μ_prep of {sample} {got} (default {want})"
      otherwise: "{kind} {got} (default {want})"
  st_why_paper: {each: paper_mismatch, join: "; ", item: *why}
  st_stale:
    each: stale
    join: "\n"
    empty: ""
    item:
      case: file
      quick: "made with another configuration than this build's default: {name}: {st_why_quick}"
      paper: "made with another configuration than this build's default: {name}: {st_why_paper}"

build:
  st_corr: "the mean normal force follows p′/Z in every test (Pearson r ≥ {r_floor:.4f}, the criterion {criterion:g})"
  verification_note:
    case: identity_checked
    true: "{st_corr}, and the Love–Weber identity Σ f_n ℓ = 3p′V behind it holds at {snapshots} snapshots"
    false: >-
      its {symbol} on this build says only that {st_corr}; the Love–Weber identity Σ f_n ℓ = 3p′V behind it is
      not checked on the walled files ({walled}), whose snapshots hold no ball–wall contacts: it is tested
      with the wall contacts in tests/physics/test_walls.py

rolling_scale:
  st_rs_outcome:
    case: precheck
    no-s-star: no s puts the loose sample's flow boundary between UC2's and UC3's interior void ratios
    pending: "the flow boundary reaches the band at s* = {rs_s_star}; the check of N_L there has not run yet"
    fail: >-
      the flow boundary reaches the band at s* = {rs_s_star}, where the median N_L at quick scale is
      {rs_nl_at_star} (the paper's 9th cycle falls at s ≈ {rs_nl_cross}): one value of s cannot meet both,
      so the paper-size runs of s* do not follow and the default stays s = 1
    pass: >-
      the flow boundary reaches the band at s* = {rs_s_star}, and its quick-scale N_L ({rs_nl_at_star})
      lets the paper-size runs of s* follow

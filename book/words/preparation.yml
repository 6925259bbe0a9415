# The preparation chapter's variable sentences (book/preparation.md): one section per cell, each entry glued
# under its key for the page's {glue:text} roles by liqdem.studies.words.glue_words. Values and case codes
# come from liqdem.studies.preparation_book; the words are the chapter's.

setup:
  p_within: {case: verdict, null: "–", reproduced: within, not reproduced: outside}
  prep_cal_seeds: {case: cal_seeds, null: "–", 1: one seed, otherwise: "{cal_seeds_words} seeds"}

rate:
  rate_not_run: "– (not run yet)"
  rate_periodic: {case: periodic, null: "{rate_not_run}", otherwise: "{periodic}"}
  rate_walls: {case: walls, null: "{rate_not_run}", otherwise: "{walls}"}
  rate_walls_int: {case: walls_int, null: "{rate_not_run}", otherwise: "{walls_int}"}
  rate_mean_periodic: {case: mean_periodic, null: "{rate_not_run}", otherwise: "{mean_periodic}"}
  rate_mean_walls: {case: mean_walls, null: "{rate_not_run}", otherwise: "{mean_walls}"}
  rate_mean_walls_int: {case: mean_walls_int, null: "{rate_not_run}", otherwise: "{mean_walls_int}"}
  rate_mean_periodic_ok: {case: periodic_within, null: "–", true: within, false: outside}
  rate_mean_walls_ok: {case: walls_within, null: "–", true: within, false: outside}
  rate_mean_walls_int_ok: {case: walls_int_within, null: "–", true: within, false: outside}
  rate_nseeds: {case: n_seeds, null: "–", 1: one seed, otherwise: "{n_seeds_words} seeds"}
  pw_nseeds: {case: paper_walls_seeds, null: "–", 1: one seed, otherwise: "{paper_walls_seeds_words} seeds"}
  rate_int_trend: {case: trend, none: "– (not run at I/4)", some: "{trend_k} of {trend_n}"}
  rate_mean_reading:
    case: reading
    not run: "{rate_not_run}"
    rate-free: >-
      the global void ratio, the one compared with the paper's, is a function of μ_prep and not of the
      compression rate at the protocol's inertial number
    rate-dependent: >-
      the global void ratio depends on the compression rate at the protocol's inertial number, so the
      preparation needs a lower one

as_stated:
  stated_not_run: "– (paper_size_phi0_paper not run yet)"
  uc3_flow_phi0:
    case: flows
    false: no φ0 of the curve makes the loose sample flow
    true: the loose sample flows in some seeds at φ0 = {flow_phi0}
  paper_uc3_max: {case: uc3_max, null: "{stated_not_run}", otherwise: "{uc3_max}"}
  offset_g: {case: offset, null: "{stated_not_run}", otherwise: "{offset}"}

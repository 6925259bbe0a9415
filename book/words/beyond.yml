# The variable sentences of the chapter 'Beyond the paper' (book/beyond.md): one section per cell, each entry
# glued under its key for the page's {glue:text} roles by liqdem.studies.words.glue_words. Values and case
# codes come from liqdem.studies.beyond_book (and the studies it calls); the words are the chapter's.

setup:
  rob_nseeds: {case: rob_n, 1: one seed, otherwise: "{rob_n_words} seeds"}
  csr_nseeds: {case: csr_n, 1: one seed, otherwise: "{csr_n_words} seeds"}
  size_nseeds_ci: {case: size_n_ci, 1: one seed, otherwise: "{size_n_ci_words} seeds"}
  size_nseeds_quick: {case: size_n_quick, 1: one seed, otherwise: "{size_n_quick_words} seeds"}
  size_nseeds_paper: {case: size_n_paper, 1: one seed, otherwise: "{size_n_paper_words} seeds"}
  csr_range: {each: csr_values, item: "{csr:.2f}", join: ", ", empty: ""}
  # how a file differs from today's default, one difference an item (beyond_book.mismatch_items)
  why_robustness:
    each: robustness_mismatch
    join: "; "
    item: &why
      case: kind
      unrecorded: it was made before the files recorded their configuration (an earlier default)
      mu_prep: "μ_prep of {sample} {got} (default {want})"
      otherwise: "{kind} {got} (default {want})"
  why_csr: {each: csr_mismatch, join: "; ", item: *why}
  why_size: {each: size_mismatch, join: "; ", item: *why}
  beyond_stale:
    each: stale
    join: "; "
    empty: none
    item: {case: file, robustness: "{name}.nc: {why_robustness}", csr: "{name}.nc: {why_csr}", size: "{name}.nc: {why_size}"}
  beyond_all_default:
    case: all_default
    true: all three files were made with it
    false: some files were not made with it, see the list

spread:
  claims_every: {each: claims_every, item: "{name} ({k} of {n})", empty: none}
  claims_some: {each: claims_some, item: "{name} ({k} of {n})", empty: none}
  claims_never: {each: claims_never, item: "{name} ({k} of {n})", empty: none}

csr:
  csr_ran: {each: ran, item: "{q:g}", join: ", ", empty: ""}
  csr_seeds: {each: seeds, item: "{seed}", join: ", ", empty: ""}
  csr_left: {each: left, item: "{q:g}", join: ", ", empty: ""}
  csr_grid:
    case: has_left
    false: "q_amp = {csr_ran} kPa, seeds {csr_seeds}"
    true: "q_amp = {csr_ran} kPa, seeds {csr_seeds} (of the campaign's amplitudes, {csr_left} kPa have not been run yet)"
  csr_why: {each: csr_mismatch, join: "; ", item: *why}
  csr_stale_note:
    case: csr_stale
    false: ""
    true: >-
      NOT the default configuration of this book: {csr_why}. The table and the figure below are those of the
      configuration the file was made with.

fit:
  csr_fit:
    case: has_fit
    true: "fit through {runs} liquefied runs: CSR = {a:.3f} N_L^(-{b:.3f})"
    false: too few liquefied runs for a fit

threshold:
  csr_low: {case: has_low, false: "", true: ", at {low_q:.0f} kPa only {low_ru:.2f}"}
  csr_thresholds:
    each: seed_thresholds
    join: "; "
    empty: ""
    item: {case: has_pair, true: "seed {seed}: {lo:.0f} → {hi:.0f} kPa", false: "seed {seed}: –"}

size:
  ev_own:
    case: own_case
    none: no paper-scale run in the size check
    one: "the size check's run at the paper's size (seed {own_seeds}; UC3 {own_uc3})"
    many: "the size check's runs at the paper's size (seeds {own_seeds}; UC3 {own_uc3})"
  ev_ens_seeds: {case: ens_n, 1: one seed, otherwise: "{ens_n_words} seeds"}
  ev_ens:
    case: has_ens
    false: "; the default's paper-size ensemble has not been run yet"
    true: " and the default's paper-size ensemble, {ev_ens_seeds} ({ens_seeds}; UC3 {ens_uc3})"
  size_paper_evidence: "{ev_own}{ev_ens}"
  sv_differ: {each: differ, item: "{test} ({got}, the paper: {want})", join: ", "}
  sv_as_paper: {each: as_paper, item: "{test}", join: ", "}
  sv_while: {case: n_as_paper, 0: "", 1: ", while {sv_as_paper} does", 2: ", while {sv_as_paper} do"}
  size_verdict:
    case: n_differ
    0: "At {scale} scale every sample responds as the paper's."
    1: "At {scale} scale {sv_differ} does not respond as the paper's{sv_while}."
    2: "At {scale} scale {sv_differ} do not respond as the paper's{sv_while}."

walls:
  size_no_walls:
    case: has_rows
    true: ""
    false: "no paper-scale run in size.nc: make data SCALE=paper, then python -m liqdem.studies.ensemble --only size"

mu_gap:
  dmu_23: {case: has_gap, false: "(not recorded in this file)", true: "{gap:.4f}"}

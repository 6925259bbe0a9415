# The model chapter's variable sentences (book/model.md): one section per cell, each entry glued under
# its key for the page's {glue:text} roles by liqdem.studies.words.glue_words. Values and case codes come
# from liqdem.studies.model_book (and the studies it calls); the words are the chapter's.

setup:
  m_reading: "{reading} ({lever_arm}), k_r with {rolling_radius}"
  m_boundary: {case: boundary, walls: six frictionless walls, otherwise: periodic cell}
  dt_tried: {case: dt_list_case, some: "{dt_list}", not-run: other factors, otherwise: no other factor}
  dt_none: {case: dt_n_tried, 2: neither, 1: it not, otherwise: none}
  dt_found:
    case: dt_case
    not-run: has not run yet
    unfinished: has not finished
    none-same: found {dt_none} the same
    some-same: found {dt_same} the same within the seed scatter

yade:
  m_yade_head: >-
    the fraction of sliding contacts of a shared {pack_n}-sphere periodic packing, sheared at constant volume
    by liqdem and by YADE {sc_yade} (the same Hertz–Mindlin law)
  m_yade_check:
    case: case
    differ: "{m_yade_head}: the two differ by up to {sc_max_diff} points, more than the {sc_agree} points allowed"
    agree: >-
      {m_yade_head}: the two agree within {sc_max_diff} points (allowed: {sc_agree}) at every strain, tolerance
      and variant while p′ lasts, within {sc_roll_diff} points with Table 1's rolling spring

model_form:
  mf_earlier:
    case: earlier_case
    none: ""
    some: >-
      The responses of {earlier_files} were classified when the files were combined, by an earlier rule
      ({earlier_rules}: a drop of q of 5 % of its running maximum, and at least 2 kPa), not by today's classifier
      (the larger of 2 % of the peak and twice the noise of q); the files keep no curves to classify again.
      Today's classifier sees smaller quasi-steady states, so a D of these rows may be a small Q; rerunning the
      campaigns (make beyond) classifies them again.
  mf_best: {case: has_best, true: "{best_name}", false: none yet}
  mf_nl_rows: {each: mf_nl_rows, item: "{name} ({k} of {n})", empty: none}
  mf_resp_rows: {each: mf_resp_rows, item: "{name} ({k} of {n})", empty: none}
  mf_best_default:
    case: best_is_default
    null: today's default is {default}
    true: it is today's default
    false: today's default is {default}, not this row
  mf_within:
    case: n_near
    0: No row comes within ±{e_tol:g} of the paper's void ratios
    1: "{near_rows} comes within ±{e_tol:g} of the paper's void ratios"
    2: "{near_rows} come within ±{e_tol:g} of the paper's void ratios"
  mf_runner_up:
    case: has_second
    false: none
    true: "{second_name} at {second_distance:.3f} (Δ {second_delta:.3f})"
  mf_other_walls:
    each: other_walls
    join: "; "
    empty: none
    item:
      case: case
      not-run: "{name}: not run yet"
      denser: "{name}: denser than the chosen row at quick scale (Δe {deltas})"
      not-denser: "{name}: not denser in every sample than the chosen row at quick scale (Δe {deltas})"
  mf_walls_order:
    case: order_case
    none: fewer than two walled rows are ranked yet
    same: >-
      the walled rows keep their quick-scale order of density at the paper's size (densest first:
      {order_paper})
    different: >-
      the walled rows do not keep their quick-scale order of density at the paper's size (densest first,
      quick: {order_quick}; paper: {order_paper})
  mf_length_contrast:
    each: length_contrast
    join: "; "
    empty: not run yet
    item: "{boundary}: N_L {n_l_a} (length) against {n_l_b} (contact_radius), mean void ratios within {max_de:.3f}"
  mf_behaviour_best_two:
    each: best_two
    join: "; "
    empty: "–"
    item: &behaviour >-
      {name}: responses as the paper's {matches} of {of}, liquefies in {liquefied} of {ran} seeds
      (N_L within {paper_nl} ± 2 in {within})

calibrated:
  cal_behaviour: {each: calibrated, join: "; ", empty: "", item: *behaviour}
  cal_nl_bracket:
    case: between
    true: the paper's N_L = {paper_nl} lies between the two readings' seed means of N_L ({means})
    false: the paper's N_L = {paper_nl} does not lie between the two readings' seed means of N_L ({means})

stage2:
  ps_verdict:
    case: any_eligible
    false: >-
      no row prepared with the paper's μ_prep is eligible, so by the rule's addendum the default stays the
      calibrated configuration
    true: "rows prepared with the paper's μ_prep are eligible: {eligible_rows}"

stage3:
  ps3_shift:
    case: shift_case
    none: "–"
    denser: is denser between the walls than at quick scale, by {shift_min:.3f}–{shift_max:.3f} in e
    differs: differs from quick scale by {shift_min:+.3f} to {shift_max:+.3f} in e
  ps3_box:
    case: uc3_case
    not-run: the rule's first row has not run yet
    run: the loose sample of the rule's first row flows in {uc3_flows} of {uc3_n} seeds
  ps3_pruned:
    each: pruned
    join: "; "
    empty: nothing
    item:
      case: is_uc3
      true: "{test} of {label} (at quick: UC3 flows in 0 of {seeds} seeds)"
      false: "{test} of {label} (at quick: median N_L {median_n_l:.0f}, a seed without liquefaction counted as 30)"
  ps3_premise:
    case: premise
    none: has not run yet
    holds: flows in {uc3_flows} of {uc3_n} seeds ({uc3_letters}), so the premise holds and the pruning stands
    fails: "flows in {uc3_flows} of {uc3_n} seeds ({uc3_letters}), so the premise fails: the pruned cases must run"
  ps3_why_count: {case: eligible_case, some: "{n_eligible}", neither: neither, none: none, otherwise: ""}
  ps3_why_verb: {case: plural, true: are, otherwise: is}
  ps3_why_default:
    case: default_case
    not: ""
    only: >-
      , and the default, whose μ_prep were calibrated to the paper's void ratios, is the only eligible row
      (largest |Δe| {deviation:.3f})
    eligible: >-
      , and the default, whose μ_prep were calibrated to the paper's void ratios, is eligible
      (largest |Δe| {deviation:.3f})
    otherwise: ""
  ps3_why:
    case: why_case
    none: no row has run at the paper's size yet
    some: >-
      {ps3_why_count} of the {n_others} rows prepared with the paper's μ_prep {ps3_why_verb} eligible
      (every sample's e within ±{e_tol:g} of the paper's between the walls){ps3_why_default}

rolling_scale:
  rs_round2:
    case: round2
    none: "no s: every boundary of its map lies above the band's middle, so the default stayed s = 1"
    picked: an s* on its map alone
  rs_verdict:
    case: outcome
    none: >-
      no s — every boundary of the map lies on one side of the band's middle, so the default stays s = 1 and
      no paper-size run follows
    picked: s* = {rs_s_star}, where the boundary crosses the band's middle
  rs_gap_side:
    case: gap
    below: "{rs_gap} below the band's middle"
    above: still {rs_gap} above the band's middle
    none: "–"
  rs_other_text: {case: other, none: no s of the map, some: "{rs_other}"}
  rs_cross_text:
    case: cross
    found: s ≈ {rs_nl_cross} (between s = {rs_nl_cross_between})
    below: no s of stage B (a weaker limit than any run)
    above: no s of stage B (a stronger limit than any run)
    none: not known yet
  rs_medians_text: {case: medians, some: "{rs_nl_medians}", none: none yet}
  rs_loose_text:
    case: loose
    some: >-
      at the knob's limit μ_prep = {rs_mu_limit} (the test's own friction) the seed-mean e is {rs_loose},
      against the targets {rs_loose_targets}
    none: the addition at the knob's limit has not run yet
  rs_precheck:
    case: precheck
    no-s-star: does not apply (no s*)
    pending: >-
      waits for stage B′ (UC1-cyclic at s = {rs_weak_s}), whose median is the neighbour below s*
    pass: "passes: {rs_nl_at_star} at s*, so stage C runs s* at the paper's size"
    fail: >-
      fails: {rs_nl_at_star} at s*, below {rs_precheck_min}, so the two targets are judged incompatible for
      this model at quick scale and stage C does not run

critical_state:
  cs_usable:
    case: usable_case
    exact: exactly the samples that did not flow
    mixed: "{cs_usable_flowed} of them flowed, and {cs_still_unusable} of the samples that did not flow were left out"

# The micromechanics chapter's variable sentences (book/micromechanics.md), glued by
# liqdem.studies.words.glue_words; the values and case codes come from liqdem.studies.micromechanics and
# liqdem.studies.sliding_book.

setup:
  m_quick: {each: m_quick_items, item: "{test} {k} of {n} seeds", join: "; ", empty: not run yet}
  m_paper: {each: m_paper_items, item: "{test} {k} of {n} seeds", join: "; ", empty: not run yet}

sliding:
  sc_verdict:
    case: case
    spring: >-
      the fraction comes from the contact law, Table 1's rolling spring, and not from a bug. Without rolling
      resistance the same Hertz–Mindlin law puts {sc_free} % of the contacts of the shared case at the Coulomb
      cap; with the spring, {sc_roll} %. liqdem and YADE agree within {sc_max_diff} points at every strain,
      tolerance and variant while p' lasts, the rolling spring included
    agree: >-
      liqdem and YADE agree within {sc_max_diff} points, but Table 1's rolling spring does not lift the fraction
      ({sc_roll} % with it, {sc_free} % without): its cause is still open
    differ: >-
      liqdem and YADE differ by up to {sc_max_diff} points on the shared case, more than the {sc_agree} points
      allowed: the independent code does not confirm the fraction

fix:
  sc_fix_when:
    case: as_fixed
    true: was made after the fix (its measured column equals the δ-from-F_n one)
    false: was made before the fix (its measured column is the old count)

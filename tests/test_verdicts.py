"""liqdem.studies.verdicts: the verdict marks a page states a claim's verdict with, the rule of an
ensemble's verdict, and the collector that finds two verdicts for one claim on one scope."""

import pytest

from liqdem.studies import verdicts


def test_a_mark_is_its_text_for_the_reader_and_a_span_for_the_check():
    m = verdicts.Mark("UC3-static-liquefaction", "paper", "not reproduced", "not <reproduced>")
    assert repr(m) == "not <reproduced>"
    assert m._repr_html_() == ('<span class="claim-verdict" data-claim="UC3-static-liquefaction" data-scope="paper" '
                               'data-verdict="not">not &lt;reproduced&gt;</span>')
    assert repr(verdicts.Mark("a", "build", "partly")) == "a"
    with pytest.raises(ValueError):
        verdicts.Mark("a", "somewhere", "partly")
    with pytest.raises(ValueError):
        verdicts.Mark("a", "build", "maybe")
    ms = verdicts.Marks([verdicts.Mark("a", "build", "partly"), verdicts.Mark("b", "build", "reproduced")])
    assert repr(ms) == "a, b" and ms._repr_html_().count("claim-verdict") == 2
    assert repr(verdicts.Marks([])) == "none" == verdicts.Marks([])._repr_html_()


def test_an_ensemble_s_verdict_is_the_best_outcome_most_decided_seeds_reach():
    R, P, N = "reproduced", "partly", "not reproduced"
    assert verdicts.of_seeds([R, R, P]) == R
    assert verdicts.of_seeds([P, P, P]) == P  # partly in every seed is partly, not 'not reproduced'
    assert verdicts.of_seeds([R, P, N]) == P and verdicts.of_seeds([P, R, P]) == P
    assert verdicts.of_seeds([N, N, N]) == N and verdicts.of_seeds([R, N, N, P]) == N
    assert verdicts.of_seeds([R, R, N, N]) == N  # a tie is no majority
    assert verdicts.of_seeds([None, R]) == R and verdicts.of_seeds([None]) is None
    assert verdicts.ensemble({"symbols": "✔ ✘ – ✔"}) == R and verdicts.ensemble(None) is None


def test_the_collector_finds_every_mark_and_every_disagreement():
    same = verdicts.span("c1", "paper", "not reproduced", "0 of 3")
    page_a = f"<article><p>at the paper's size: {same}; {verdicts.span('c2', 'quick', 'reproduced', '5 of 5')}</p></article>"
    marks = verdicts.collect(page_a)
    assert [(m["claim"], m["scope"], m["verdict"], m["text"]) for m in marks] == [
        ("c1", "paper", "not", "0 of 3"), ("c2", "quick", "reproduced", "5 of 5")]
    # one claim with the same verdict on two pages, and another verdict on another scope: no disagreement
    page_b = (f"<p><span style='x'>{same}</span> {verdicts.span('c1', 'quick', 'reproduced', '4 of 5')}</p>")
    assert verdicts.disagreements({"a": page_a, "b": page_b}) == []
    # the same (claim, scope) partly on one page and not on another: caught, with both places named
    page_c = f"<p>{verdicts.span('c1', 'paper', 'partly', 'partly')}</p>"
    bad = verdicts.disagreements({"a": page_a, "c": page_c})
    assert len(bad) == 1 and bad[0].startswith("c1 (paper): ") and "a: '0 of 3'" in bad[0] and "c: 'partly'" in bad[0]
    # and a mark the check cannot read
    odd = '<span class="claim-verdict" data-claim="c1" data-scope="paper" data-verdict="yes">yes</span>'
    assert len(verdicts.disagreements({"d": odd})) == 1


def test_a_verdict_in_words_is_a_mark_and_a_missing_one_plain_text():
    m = verdicts.stated("UC1-cyclic-ninth-cycle", "paper", "partly")
    assert repr(m) == "partly reproduced" and 'data-verdict="partly"' in m._repr_html_()
    assert repr(verdicts.stated("x", "paper", None)) == "not decided yet"

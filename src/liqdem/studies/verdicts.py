"""A claim's verdict as a page states it, machine-readable, so that the book can check that no two
pages (or two places of one page) give one claim two verdicts on the same data.

A verdict is stated with a *mark*: the words the reader sees inside
``<span class="claim-verdict" data-claim="ID" data-scope="SCOPE" data-verdict="V">…</span>``, where V is
one of :data:`VERDICTS` (``reproduced``, ``partly``, ``not``) and SCOPE names the data the verdict is
decided on (:data:`SCOPES`).  The scope matters: this build's seed, the quick-scale ensemble and the
paper-size ensemble legitimately differ, and only marks of one (claim, scope) must agree.  The check is
``tests/book/test_html.py`` (:func:`collect` over every built page, :func:`disagreements`).

How a chapter states a verdict:

- in a sentence: glue a :class:`Mark` (or a :class:`Marks` list) and paste it with the ``{glue:}`` role
  (not ``{glue:text}``, which keeps the text only and drops the mark)::

      glue("uc3_paper", verdicts.Mark("UC3-static-liquefaction", "paper", "not reproduced", "not reproduced"),
           display=False)
      ... its loose sample's flow is {glue:}`uc3_paper` at the paper's size ...

- in a table built with ``figures.html_table(..., escape=False)``: put :func:`span` (escaped text inside)
  in the cell;
- for an ensemble, decide the verdict with :func:`of_seeds` on its per-seed outcomes
  (``studies.outcomes.outcomes``), or :func:`ensemble` on its :func:`studies.outcomes.column` entry,
  never by hand, so that every page applies the same rule to the same file.
"""

from __future__ import annotations

import html
from html.parser import HTMLParser

VERDICTS = {"reproduced": "reproduced", "partly": "partly", "not reproduced": "not"}
"""A claim's outcome (:mod:`liqdem.claims`) → its ``data-verdict``."""
SCOPES = {
    "build": "this build's data (data/SCALE, seed 1)",
    "quick": "the robustness campaign at quick scale (book/data/beyond/robustness.nc, every seed)",
    "paper": "the default's paper-size ensemble (book/data/beyond/paper_size_default.nc, every seed)",
}
"""The data a verdict can be stated on (``data-scope``)."""
CLASS = "claim-verdict"


def code(verdict: str) -> str:
    """The ``data-verdict`` of an outcome ('not reproduced' → 'not'); a code passes unchanged."""
    if verdict in VERDICTS:
        return VERDICTS[verdict]
    if verdict in VERDICTS.values():
        return verdict
    raise ValueError(f"not a verdict: {verdict!r} (one of {', '.join(VERDICTS)})")


def span(claim: str, scope: str, verdict: str, text: str) -> str:
    """The mark of a claim's verdict: ``text`` (HTML-escaped) in a ``claim-verdict`` span."""
    if scope not in SCOPES:
        raise ValueError(f"unknown scope {scope!r} (one of {', '.join(SCOPES)})")
    a = html.escape
    return (f'<span class="{CLASS}" data-claim="{a(claim)}" data-scope="{a(scope)}" '
            f'data-verdict="{code(verdict)}">{a(str(text))}</span>')


class Mark:
    """A glue-able verdict: its text/plain is ``text``, its text/html the :func:`span`."""

    def __init__(self, claim: str, scope: str, verdict: str, text: str | None = None):
        self.claim, self.scope, self.verdict = claim, scope, verdict
        self.text = claim if text is None else str(text)
        span(claim, scope, verdict, self.text)  # validate now, not when the page renders

    def __repr__(self):
        return self.text

    def _repr_html_(self):
        return span(self.claim, self.scope, self.verdict, self.text)


WORDS = {"reproduced": "reproduced", "partly": "partly reproduced", "not reproduced": "not reproduced"}


def stated(claim: str, scope: str, outcome: str | None, missing: str = "not decided yet"):
    """The verdict in words ('partly reproduced'), as a :class:`Mark`; ``missing`` (plain text) without one."""
    return _Text(missing) if outcome is None else Mark(claim, scope, outcome, WORDS[outcome])


class _Text(str):
    """Plain text for ``glue`` (its repr is itself, without quotes)."""

    def __repr__(self):
        return str(self)


class Marks:
    """Several :class:`Mark` in one glue, joined by ``sep`` (``empty`` when there are none)."""

    def __init__(self, marks, sep: str = ", ", empty: str = "none"):
        self.marks, self.sep, self.empty = list(marks), sep, empty

    def __repr__(self):
        return self.sep.join(m.text for m in self.marks) or self.empty

    def _repr_html_(self):
        return html.escape(self.sep).join(m._repr_html_() for m in self.marks) or html.escape(self.empty)


def of_seeds(values) -> str | None:
    """The verdict of a claim over an ensemble's seeds (outcomes per seed, None where undecided): the best
    outcome that more than half of the decided seeds reach or exceed ('reproduced' when most seeds
    reproduce it, else 'partly' when most at least partly do, else 'not reproduced'); None if no seed
    decides it."""
    got = [v for v in values if v is not None]
    if not got:
        return None
    rank = {"not reproduced": 0, "partly": 1, "reproduced": 2}
    for level in ("reproduced", "partly"):
        if 2 * sum(rank[v] >= rank[level] for v in got) > len(got):
            return level
    return "not reproduced"


SYMBOLS = {"✔": "reproduced", "≈": "partly", "✘": "not reproduced", "–": None}


def ensemble(entry: dict | None) -> str | None:
    """:func:`of_seeds` of one claim's :func:`liqdem.studies.outcomes.column` entry (its ``symbols``)."""
    if not entry:
        return None
    return of_seeds([SYMBOLS[s] for s in entry["symbols"].split()])


class _Collector(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.marks, self.open = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "span" and CLASS in (a.get("class") or "").split():
            self.marks.append({"claim": a.get("data-claim"), "scope": a.get("data-scope"),
                               "verdict": a.get("data-verdict"), "text": ""})
            self.open.append(len(self.marks) - 1)
        elif tag == "span":
            self.open.append(None)

    def handle_endtag(self, tag):
        if tag == "span" and self.open:
            self.open.pop()

    def handle_data(self, data):
        for k in self.open:
            if k is not None:
                self.marks[k]["text"] += data


def collect(page_html: str) -> list[dict]:
    """Every verdict mark of a page: {"claim", "scope", "verdict", "text"}, in page order."""
    c = _Collector()
    c.feed(page_html)
    for m in c.marks:
        m["text"] = " ".join(m["text"].split())
    return c.marks


def disagreements(pages: dict[str, str]) -> list[str]:
    """One line per (claim, scope) that the pages ({name: html}) mark with more than one verdict, naming
    where each verdict is stated; a mark whose verdict or scope is unknown is reported too."""
    seen: dict[tuple, dict[str, list[str]]] = {}
    bad = []
    for name, text in pages.items():
        for m in collect(text):
            where = f"{name}: {m['text']!r}"
            if m["verdict"] not in VERDICTS.values() or m["scope"] not in SCOPES:
                bad.append(f"{where}: verdict {m['verdict']!r}, scope {m['scope']!r} unknown")
                continue
            seen.setdefault((m["claim"], m["scope"]), {}).setdefault(m["verdict"], []).append(where)
    for (claim, scope), by in sorted(seen.items()):
        if len(by) > 1:
            bad.append(f"{claim} ({scope}): " + "; ".join(f"{v} in {', '.join(w[:3])}" for v, w in sorted(by.items())))
    return bad

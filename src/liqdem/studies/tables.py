"""Tables and glued words of the book: HTML tables of rows, and the text forms of numbers.

A chapter builds its rows with the studies' functions and shows them with :func:`html_table`; the
numbers of its sentences are glued with :func:`glue_all` (MyST-NB ``glue``), words as :class:`Plain`.
"""

from __future__ import annotations

import html as _html

OUTCOME_STYLE = {"reproduced": ("✔", "#1a7f37"), "partly": ("≈", "#9a6700"), "not reproduced": ("✘", "#cf222e")}


class Plain:
    """A string whose text/plain form is itself (no quotes), for MyST-NB ``glue`` of words."""

    def __init__(self, text):
        self.text = str(text)

    def __repr__(self):
        return self.text

    def _repr_pretty_(self, p, cycle):
        """The text/plain form that MyST-NB's ``glue`` stores and its ``{glue:text}`` role reads back with
        ``ast.literal_eval``: the text itself, quoted only where that would read it as another text (a number
        that loses its trailing zeros, "0.020" as 0.02; "15, 12" as a tuple)."""
        p.text(self.text if read_back(self.text) == self.text else repr(self.text))

    def __eq__(self, other):
        return isinstance(other, Plain) and other.text == self.text

    def __hash__(self):
        return hash(self.text)


def read_back(text: str) -> str:
    """What a ``{glue:text}`` role without a format shows of the text/plain ``text``: ``str`` of its
    ``ast.literal_eval`` where that parses, else the text (MyST-NB's ``format_plain_text``)."""
    from ast import literal_eval
    try:
        return str(literal_eval(text))
    except (SyntaxError, ValueError, TypeError, MemoryError, RecursionError):
        return text


def glue_all(values: dict, glue=None) -> None:
    """Glue every ``{name: value}`` for the page's ``{glue:text}`` roles, without displaying it; ``glue``
    defaults to :func:`myst_nb.glue` (a stand-in for tests)."""
    if glue is None:
        from myst_nb import glue
    for name, value in values.items():
        glue(name, value, display=False)


WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def number(n: int) -> str:
    """A count as the chapters write it in prose: 'three' up to ten, digits above."""
    return WORDS[n] if 0 <= n < len(WORDS) else str(n)


def counted(n: int, one: str, many: str) -> str:
    """A count with the chapter's noun as the chapters write it in prose: ``counted(3, "seed", "seeds")``
    is 'three seeds', ``counted(1, …)`` 'one seed' (:func:`number`)."""
    return f"{number(n)} {one if n == 1 else many}"


def listing(items, template: str, empty: str, sep: str = ", ") -> Plain:
    """Items (dicts) as a chapter lists them: each ``template`` filled with an item's fields, joined by ``sep``;
    ``empty`` where there are none (``listing(rows, "{name} ({k} of {n})", "none")``)."""
    return Plain(sep.join(template.format(**x) for x in items) or empty)


def and_list(items) -> str:
    """Items as the chapters list them in prose: "a", "a and b", "a, b and c"; "" for none."""
    items = [str(x) for x in items]
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else "".join(items)


def say(templates: dict, case, **values) -> Plain:
    """The chapter's sentence for ``case`` out of its ``templates`` ({case: text with ``{name}`` fields}),
    filled with ``values``: the study decides the case, the chapter holds the words."""
    return Plain(templates[case].format(**values))


def seed_span(seeds) -> str:
    """Seeds as the book writes them: "1–5" for a run of consecutive seeds, "1 / 3 / 7" otherwise,
    "–" for none (sorted, each once)."""
    s = sorted({int(x) for x in seeds})
    if not s:
        return "–"
    return f"{s[0]}–{s[-1]}" if len(s) > 1 and s == list(range(s[0], s[-1] + 1)) else " / ".join(map(str, s))


def table1_rows():
    """(field, value, unit, meaning) for every field of :class:`liqdem.presets.Table1`, from its declarations."""
    from ..paramspec import rows
    from ..presets import TABLE1, Table1
    return [(name, getattr(TABLE1, name), unit, doc) for name, _, unit, _, doc in rows(Table1)]


def html_table(rows, header, escape=True, cls=""):
    """A small HTML table for notebook output (rendered by MyST-NB) in a container that scrolls sideways
    when the table is wider than the page; ``cls`` adds CSS classes."""
    from IPython.display import HTML
    e = _html.escape if escape else (lambda s: s)
    head = "".join(f"<th>{e(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return HTML(f'<div class="liqdem-scroll" style="overflow-x:auto"><table class="table liqdem-table {cls}">'
                f'<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>')


def show(rows, header, missing: str | None = None, note: str | None = None, **values) -> None:
    """Display ``rows`` as an :func:`html_table` when there are any, then print ``note`` filled with
    ``values`` (if given); print ``missing`` (if given) when ``rows`` is None (its input not there yet)."""
    if rows is None:
        if missing:
            print(missing)
        return
    if rows:
        from IPython.display import display
        display(html_table(rows, header))
        if note:
            print(note.format(**values))


def claims_table(results, scope=None):
    """The claims as an HTML table: outcome (symbol and word, coloured), claim, paper, ours.  With ``scope``
    (:data:`liqdem.studies.verdicts.SCOPES`) each outcome is also a verdict mark of that scope."""
    from .verdicts import span
    rows = []
    for r in results:
        sym, col = OUTCOME_STYLE[r.outcome]
        word = (f"{sym} {_html.escape(r.outcome)}" if scope is None
                else span(r.claim_id, scope, r.outcome, f"{sym} {r.outcome}"))
        badge = f'<span style="color:{col};font-weight:bold;white-space:nowrap">{word}</span>'
        rows.append([f"{badge}<br><code>{_html.escape(r.claim_id)}</code>", _html.escape(r.paper_statement),
                     _html.escape(r.our_result)])
    return html_table(rows, ["outcome and claim", "the paper", "our data"], escape=False, cls="liqdem-claims")


def short_commit(c: str) -> str:
    """First 10 hex digits of a commit, keeping a ``-dirty`` suffix."""
    c = str(c)
    return c[:10] + ("-dirty" if c.endswith("-dirty") else "") if len(c) >= 10 else c


def fmt_value(v) -> str:
    """A parameter's value as the book writes it: integers plainly, floats to six significant digits."""
    if isinstance(v, int) and not isinstance(v, bool):
        return f"{v:d}"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)

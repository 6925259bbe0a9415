"""The rendered book read as a reader sees it (run by ``make book`` after the build; skipped when no
build is there): no error shown in a page, no Markdown left raw in the text, every table inside a
scroll container, every chapter opening with its verdict box, and no claim given two verdicts on one
scope by the verdict marks of the pages (``liqdem.studies.verdicts``).  A figure without axis labels is an
error (``studies.figures.style``): it fails its cell, or stands in its page, which fails here.

``LIQDEM_BOOK_HTML`` names the built HTML folder (default ``book/_build/html``).
"""

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HTML = Path(os.environ.get("LIQDEM_BOOK_HTML", ROOT / "book" / "_build" / "html"))
CHAPTERS = [p.stem for p in sorted((ROOT / "book").glob("*.md"))]
SKIP = {"genindex", "search"}

pages = sorted(p for p in HTML.glob("*.html") if p.stem not in SKIP) if HTML.is_dir() else []
built = pytest.mark.skipif(not pages, reason=f"no built book in {HTML} (make book builds it)")

RAW = [(re.compile(r"\*\*\S[^*]*\*\*|\*\*\s"), "** (bold markup left as text)"),
       (re.compile(r"`[^`\s][^`]*`"), "`…` (code markup left as text)"),
       (re.compile(r"\{(glue|doc|ref|math|numref):"), "a MyST role left as text")]
SCROLLERS = ("pst-scrollable-table-container", "liqdem-scroll", "table-wrapper")


def _soup(path):
    from bs4 import BeautifulSoup
    text = path if isinstance(path, str) else path.read_text(encoding="utf-8")
    return BeautifulSoup(text, "html.parser")


def _main(soup):
    """The page's own text: the article body (the theme's header, sidebars and "Contents" box left out)."""
    return soup.find("article") or soup.find("main") or soup


def _text_nodes(main):
    for node in main.find_all(string=True):
        if node.find_parent(["code", "pre", "script", "style", "math", "kbd", "samp"]):
            continue
        if node.find_parent(class_=re.compile(r"MathJax|math|highlight|output|cell_output|stream")):
            continue
        yield str(node)


def raw_markup(page) -> list[str]:
    """The text passages of a page that show Markdown or MyST markup as text."""
    bad = []
    for text in _text_nodes(_main(_soup(page))):
        for pat, what in RAW:
            if pat.search(text):
                bad.append(f"{what}: {text.strip()[:120]!r}")
    return bad


def unscrolled_tables(page) -> list[str]:
    """The header cells of every table of a page that sits in no container able to scroll sideways."""
    bad = []
    for table in _main(_soup(page)).find_all("table"):
        holder = table.find_parent(lambda tag: tag.name == "div" and (
            any(c in (tag.get("class") or []) for c in SCROLLERS) or "overflow" in (tag.get("style") or "")))
        if holder is None:
            bad.append(" ".join(th.get_text(" ", strip=True) for th in table.find_all("th")[:4])[:80])
    return bad


def verdict_conflicts(pages) -> list[str]:
    """The (claim, scope) pairs that the pages' verdict marks give more than one verdict
    (:func:`liqdem.studies.verdicts.disagreements`); ``pages``: {name: html or path}."""
    from liqdem.studies.verdicts import disagreements
    return disagreements({k: v if isinstance(v, str) else v.read_text(encoding="utf-8") for k, v in pages.items()})


def tracebacks(page) -> list[str]:
    """The error tracebacks a page shows (a cell, or a figure's display, that failed)."""
    text = _main(_soup(page)).get_text(" ")
    return [m.group(0)[:120] for m in re.finditer(r"Traceback \(most recent call last\).{0,200}", text, re.S)]


@built
@pytest.mark.parametrize("page", pages, ids=lambda p: p.stem)
def test_no_page_shows_an_error(page):
    bad = tracebacks(page)
    assert not bad, f"{page.name}: {len(bad)} error traceback(s), the first: {bad[0]!r}"


def test_the_checks_catch_what_they_look_for():
    page = ("<article><p>a **bold** word and `code` left raw, {glue:text}`x`</p><p><code>`fine`</code></p>"
            "<table><tr><th>wide</th></tr></table><div style='overflow-x:auto'><table><tr><th>ok</th></tr></table>"
            "</div></article>")
    assert len(raw_markup(page)) == 3
    assert unscrolled_tables(page) == ["wide"]
    assert raw_markup("<article><p>plain text, 2 * 3 = 6</p></article>") == []
    assert len(tracebacks("<article><pre>Traceback (most recent call last):\n  File x</pre></article>")) == 1
    from liqdem.studies.verdicts import disagreements, span
    one = f"<article><p>{span('UC3-static-liquefaction', 'paper', 'not reproduced', 'not reproduced')}</p></article>"
    other = f"<article><td>{span('UC3-static-liquefaction', 'paper', 'partly', '0 of 3 (≈ ≈ ≈)')}</td></article>"
    quick = f"<article><td>{span('UC3-static-liquefaction', 'quick', 'reproduced', '4 of 5')}</td></article>"
    assert verdict_conflicts({"status": one, "model": one, "beyond": quick}) == []
    assert len(verdict_conflicts({"status": one, "model": other})) == 1 == len(disagreements({"x": one + other}))


@built
@pytest.mark.parametrize("page", pages, ids=lambda p: p.stem)
def test_no_markdown_is_left_raw_in_the_text(page):
    bad = raw_markup(page)
    assert not bad, f"{page.name}: " + "; ".join(bad[:5])


@built
@pytest.mark.parametrize("page", pages, ids=lambda p: p.stem)
def test_every_table_scrolls_within_the_page(page):
    bad = unscrolled_tables(page)
    assert not bad, f"{page.name}: tables without a scroll container: {bad[:5]}"


@built
@pytest.mark.parametrize("page", [p for p in pages if p.stem in CHAPTERS], ids=lambda p: p.stem)
def test_every_chapter_opens_with_its_verdict(page):
    main = _main(_soup(page))
    box = main.find(class_="admonition")
    first_heading = main.find(["h2"])
    assert box is not None, f"{page.name}: no 'In short' box"
    assert first_heading is None or box.sourceline < first_heading.sourceline, f"{page.name}: the box is not first"


@built
def test_no_claim_has_two_verdicts_on_one_scope():
    bad = verdict_conflicts({p.stem: p for p in pages})
    assert not bad, "claims stated with two verdicts on one scope: " + " | ".join(bad[:5])

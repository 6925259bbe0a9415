"""The chapters' words files (book/words/*.yml) and their renderer, liqdem.studies.words."""

import re
import string
from pathlib import Path

import pytest
import yaml

from liqdem.studies import words
from liqdem.studies.tables import Plain

BOOK = Path(__file__).resolve().parents[1] / "book"


def _write(tmp_path, doc):
    (tmp_path / "page.yml").write_text(yaml.safe_dump(doc, allow_unicode=True), encoding="utf-8")
    words._load.cache_clear()
    return tmp_path


def test_template_choice_and_list(tmp_path):
    folder = _write(tmp_path, {"sec": {
        "a": "{n} of {m} seeds ({x:.2f})",
        "b": {"case": "flows", True: "flows", False: "does not flow"},
        "c": {"case": "code", 1: "one row", 2: "two rows", None: "no row"},
        "d": {"each": "rows", "item": {"case": "ok", True: "{name} ✔", False: "{name} ✘"}, "join": "; ", "empty": "none"},
        "e": {"each": "empty", "item": "{name}", "empty": "nothing ({a})"},
        "f": "{b}, {c}",
    }})
    got = words.sentences("page", "sec", {"n": 2, "m": 3, "x": 1 / 3, "flows": False, "code": None,
                                          "rows": [{"name": "A", "ok": True}, {"name": "B", "ok": False}], "empty": []},
                          folder)
    assert got == {"a": Plain("2 of 3 seeds (0.33)"), "b": Plain("does not flow"), "c": Plain("no row"),
                   "d": Plain("A ✔; B ✘"), "e": Plain("nothing (2 of 3 seeds (0.33))"),
                   "f": Plain("does not flow, no row")}


def test_text_codes_and_plain_codes(tmp_path):
    folder = _write(tmp_path, {"sec": {"v": {"case": "c", "partly": "≈", "none-same": "none"}}})
    assert words.sentences("page", "sec", {"c": "none-same"}, folder)["v"] == Plain("none")
    assert words.sentences("page", "sec", {"c": Plain("partly")}, folder)["v"] == Plain("≈")


@pytest.mark.parametrize("doc, values, match", [
    ({"sec": {"v": {"case": "c", "a": "x"}}}, {"c": "b"}, "no sentence for case c = 'b'"),
    ({"sec": {"v": {"case": "c", "a": "x"}}}, {}, "the case 'c' is not among the values"),
    ({"sec": {"v": "{missing}"}}, {"n": 1}, "names 'missing'"),
    ({"sec": {"v": {"each": "rows", "item": "{name}"}}}, {}, "the list 'rows'"),
])
def test_missing_inputs_name_the_entry(tmp_path, doc, values, match):
    folder = _write(tmp_path, doc)
    with pytest.raises(KeyError, match=match) as err:
        words.sentences("page", "sec", values, folder)
    assert "words page/sec/v" in str(err.value)


def test_malformed_entries_and_sections(tmp_path):
    folder = _write(tmp_path, {"sec": {"v": {"text": "x"}, "w": {"each": "r", "item": "x", "sep": ";"}}})
    with pytest.raises(ValueError, match="an entry is a template"):
        words.render({"text": "x"}, {}, "v")
    with pytest.raises(ValueError, match="not \\['sep'\\]"):
        words.render({"each": "r", "item": "x", "sep": ";"}, {"r": []}, "w")
    with pytest.raises(KeyError, match="no section 'other'"):
        words.sentences("page", "other", {}, folder)


def test_glue_words_glues_every_sentence(tmp_path):
    folder = _write(tmp_path, {"sec": {"a": "{n}", "b": "{a}{a}"}})
    glued = {}
    words.glue_words("page", "sec", {"n": 4}, glue=lambda k, v, display: glued.__setitem__(k, (v, display)),
                     folder=folder)
    assert glued == {"a": (Plain("4"), False), "b": (Plain("44"), False)}


def _fields(entry):
    if isinstance(entry, str):
        return {f for _, f, _, _ in string.Formatter().parse(entry) if f}
    if isinstance(entry, dict):
        return set().union(*(_fields(v) for k, v in entry.items() if k not in ("case", "each", "join"))) if entry else set()
    return set()


@pytest.mark.parametrize("path", sorted((BOOK / "words").glob("*.yml")), ids=lambda p: p.stem)
def test_book_words_files_are_well_formed_and_used(path):
    """Each words file parses, every entry is a template, a choice or a list, its page exists and calls
    each of its sections, and every glued key is used by a {glue:text} role of the page."""
    words._load.cache_clear()
    doc = words.load(path.stem)
    page = (BOOK / f"{path.stem}.md").read_text(encoding="utf-8")
    used = set(re.findall(r"\{glue:text\}`([A-Za-z0-9_]+)", page))
    for section, entries in doc.items():
        assert re.search(rf"glue_words\(\s*\"{path.stem}\",\s*\"{section}\"", page), f"{path.stem}.md never glues {section}"
        for key, entry in entries.items():
            words_ok = isinstance(entry, str) or (isinstance(entry, dict) and ({"case", "each"} & set(entry)))
            assert words_ok, f"{path.name} {section}/{key}: not a template, choice or list"
            assert key in used or any(f"{{{key}" in str(e) for e in entries.values()), \
                f"{path.name} {section}/{key} is glued but no role of {path.stem}.md reads it"
            assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", f.split(":")[0].split("!")[0].split(".")[0].split("[")[0])
                       for f in _fields(entry)), f"{path.name} {section}/{key}: a field that is not a name"


def test_the_undrained_ensembles_are_worded_per_ensemble():
    from liqdem.studies import monotonic
    h = {"ensembles": {"quick": ("run", {"letters": "UC1 DDD", "n": 3, "match": 7, "decided": 9}),
                       "paper": ("not-run", {"match": 0, "decided": 0})}}
    got = words.sentences("undrained", "setup", monotonic.ensemble_values(h))
    assert got["u_quick"].text == "UC1 DDD (3 seeds)" and got["u_paper"].text == "not run yet"
    assert got["u_match_quick"].text == "7 of 9 (test, seed) cases" and got["u_match_paper"].text == "–"

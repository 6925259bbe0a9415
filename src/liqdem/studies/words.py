"""The chapters' variable sentences, kept beside them in ``book/words/<page>.yml``.

A study returns numbers and case codes; the page's words file holds the sentence for each case, and
:func:`glue_words` fills and glues them for the page's ``{glue:text}`` roles. The words stay in the
book (as the chapters' prose does) and the code cells stay thin: a cell calls a study and one
``glue_words``.

A words file maps a *section* (one cell's sentences) to its entries, ``key: entry``, where an entry is

- a template, ``"the loose sample flows in {flows} of {seeds} seeds"``, filled with the values by
  :meth:`str.format` (format specs allowed, ``{de:+.3f}``);
- a choice by case, ``{case: NAME, CODE: template, ..., otherwise: template}``: the template of the
  code ``values[NAME]`` (codes are YAML scalars: ``true``, ``1``, ``null`` and text match the study's
  Python values), ``otherwise`` (if given) for any other code;
- a list, ``{each: NAME, item: template-or-choice, join: "; ", empty: "none"}``: one item per
  element of ``values[NAME]`` (each a dict, its fields added to the values), joined; ``empty`` when
  there is none.

Entries may refer to keys rendered before them in the same section (``{other_key}``).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from .tables import Plain

ENTRY_FIELDS = {"case", "each", "item", "join", "empty"}
OTHERWISE = "otherwise"


def words_dir() -> Path:
    """The book's words folder (``book/words`` of the repository)."""
    from .figures import repo_root
    return repo_root() / "book" / "words"


@lru_cache(maxsize=None)
def _load(path: str, mtime_ns: int = 0) -> dict:
    """The parsed file, cached by path and modification time (an edited words file is read again, e.g. in
    a notebook session that re-runs a cell)."""
    import yaml
    with open(path, encoding="utf-8") as f:
        doc = yaml.safe_load(f) or {}
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: a words file maps sections to entries, got {type(doc).__name__}")
    return doc


def load(page: str, folder: Path | None = None) -> dict:
    """The sections of ``<folder>/<page>.yml`` (``folder``: :func:`words_dir`)."""
    path = (folder or words_dir()) / f"{page}.yml"
    return _load(str(path), path.stat().st_mtime_ns if path.exists() else 0)


def _choose(entry: dict, values: dict, where: str) -> str:
    """The template of a choice entry for the case code ``values[entry['case']]``."""
    name = entry["case"]
    if name not in values:
        raise KeyError(f"{where}: the case {name!r} is not among the values ({', '.join(sorted(values))})")
    code = values[name]
    code = getattr(code, "text", code)
    for key in (code, str(code)):
        try:
            if key in entry and key not in ("case", OTHERWISE):
                return entry[key]
        except TypeError:        # an unhashable code
            break
    if OTHERWISE in entry:
        return entry[OTHERWISE]
    codes = [repr(k) for k in entry if k != "case"]
    raise KeyError(f"{where}: no sentence for case {name} = {code!r} (the file has {', '.join(codes)})")


def _fill(template: str, values: dict, where: str) -> str:
    try:
        return template.format(**values)
    except KeyError as e:
        raise KeyError(f"{where}: the template names {e.args[0]!r}, not among the values "
                       f"({', '.join(sorted(values))})") from None


def render(entry, values: dict, where: str = "entry") -> str:
    """The text of one words ``entry`` (a template, a choice or a list; see the module) filled with
    ``values``; ``where`` names it in errors."""
    if isinstance(entry, str):
        return _fill(entry, values, where)
    if not isinstance(entry, dict) or not ({"case", "each"} & set(entry)):
        raise ValueError(f"{where}: an entry is a template, a choice ({{case: NAME, ...}}) or a list "
                         f"({{each: NAME, item: ...}}), got {entry!r}")
    if "each" in entry:
        unknown = set(entry) - ENTRY_FIELDS
        if unknown:
            raise ValueError(f"{where}: a list entry has the fields each, item, join, empty, not {sorted(unknown)}")
        items = values.get(entry["each"])
        if items is None and entry["each"] not in values:
            raise KeyError(f"{where}: the list {entry['each']!r} is not among the values")
        texts = [render(entry["item"], {**values, **item}, f"{where}[{i}]") for i, item in enumerate(items or ())]
        return entry.get("join", ", ").join(texts) if texts else _fill(entry.get("empty", "–"), values, where)
    return _fill(_choose(entry, values, where), values, where)


def sentences(page: str, section: str, values: dict, folder: Path | None = None) -> dict[str, Plain]:
    """Every entry of ``section`` of the page's words file, rendered in file order with ``values``
    (and the entries before it): ``{key: Plain(text)}``."""
    doc = load(page, folder)
    if section not in doc:
        raise KeyError(f"book/words/{page}.yml has no section {section!r} (it has {', '.join(doc)})")
    out: dict[str, Plain] = {}
    known = dict(values)
    for key, entry in (doc[section] or {}).items():
        text = render(entry, known, f"words {page}/{section}/{key}")
        out[key] = Plain(text)
        known[key] = text
    return out


def glue_words(page: str, section: str, values: dict, glue=None, folder: Path | None = None) -> None:
    """Render ``section`` of the page's words file (:func:`sentences`) and glue each sentence under its
    key, without displaying it (nothing returned, so a cell that ends with it shows nothing); ``glue``
    defaults to :func:`myst_nb.glue`."""
    from .tables import glue_all
    glue_all(sentences(page, section, values, folder), glue)

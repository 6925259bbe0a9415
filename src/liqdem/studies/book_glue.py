"""Hand a chapter's values to MyST-NB's ``glue``, for the ``{glue:text}`` roles of its sentences."""

from __future__ import annotations


def glue_all(values: dict, glue=None) -> None:
    """Glue every ``{name: value}`` of ``values`` without displaying it; ``glue`` defaults to
    :func:`myst_nb.glue` (a stand-in for tests)."""
    if glue is None:
        from myst_nb import glue
    for name, value in values.items():
        glue(name, value, display=False)


WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def number(n: int) -> str:
    """A count as the chapters write it in prose: 'three' up to ten, digits above."""
    return WORDS[n] if 0 <= n < len(WORDS) else str(n)

#!/usr/bin/env python3
"""Regenerate the tables of data_schema/README.md from data_schema/schema.json.

Usage::

    python data_schema/render.py          # rewrite the generated section in place
    python data_schema/render.py --check  # exit 1 if README.md is out of date

Only the text between the BEGIN/END markers is generated; the prose around it
is hand-written.  Standalone on purpose (standard library only), so it runs
without liqdem installed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCHEMA = HERE / "schema.json"
README = HERE / "README.md"
BEGIN = "<!-- BEGIN GENERATED TABLES (data_schema/render.py; do not edit by hand) -->"
END = "<!-- END GENERATED TABLES -->"


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _code(text) -> str:
    return f"`{text}`"


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def _required(entry: dict) -> str:
    if entry.get("required"):
        return "yes"
    cond = entry.get("required_when")
    if cond:
        return f"if {cond['attr']} = {cond['equals']}"
    if entry.get("group"):
        return f"no (group {entry['group']})"
    return "no"


def _length(d: dict) -> str:
    if d.get("length") is not None:
        return str(d["length"])
    if d.get("length_attr"):
        return f"= attribute {d['length_attr']}"
    return "any"


def _units(v: dict) -> str:
    """The units cell: the units, and the CF standard name where the schema gives one."""
    if v["units"] is None:                                # text: no units
        return "(text)"
    text = _code(v["units"])
    return f"{text}, standard_name {_code(v['standard_name'])}" if v.get("standard_name") else text


def _dims(dims) -> str:
    if dims is None:
        return "any of the dimensions"
    return "(" + ", ".join(dims) + ")" if dims else "scalar"


def render(schema: dict) -> str:
    """The generated markdown section (markers included) for ``schema``."""
    out = [BEGIN, "", f"Schema version: **{schema['schema_version']}**", ""]
    for kind in sorted(schema["kinds"]):
        spec = schema["kinds"][kind]
        out += [f"### Kind `{kind}`", "", spec["description"], ""]
        if spec.get("extends"):
            out += [f"Everything of kind `{spec['extends']}`, and (entries of the same name replace "
                    "that kind's):", ""]
        if spec.get("numeric_variables_need_units"):
            out += ["Every numeric variable, listed or not, has a `units` attribute.", ""]
        if spec.get("missing_as_nan"):
            out += ["Float variables may hold NaN: a value that is missing (e.g. a case that failed).", ""]
        out += ["#### Dimensions", ""]
        out += _table(["name", "length", "meaning"],
                      [[_code(d["name"]), _length(d), d["meaning"]] for d in spec["dims"]])
        out += ["", "#### Variables", ""]
        out += _table(
            ["name", "dims", "dtype", "units", "required", "long_name", "meaning"],
            [[_code(v["name"]), _dims(v["dims"]), v["dtype"], _units(v), _required(v),
              v["long_name"], v["meaning"] + (f" Non-finite values allowed: {v['nonfinite']}." if v.get("nonfinite") else "")]
             for v in spec["variables"]])
        if spec.get("groups"):
            out += ["", "Optional groups:", ""]
            out += [f"- `{g}`: {text}" for g, text in sorted(spec["groups"].items())]
        out += ["", "#### Global attributes", ""]
        rows = []
        for a in spec["attributes"]:
            notes = []
            if a.get("allowed"):
                notes.append("one of " + ", ".join(_code(x) for x in a["allowed"]))
            if a.get("format"):
                notes.append(f"format {a['format']}")
            if a.get("units"):
                notes.append(f"units {_code(a['units'])}")
            rows.append([_code(a["name"]), a["type"], _required(a), "; ".join(notes),
                         a["meaning"]])
        out += _table(["name", "type", "required", "constraints", "meaning"], rows)
        out.append("")
    out.append(END)
    return "\n".join(out)


def splice(readme_text: str, generated: str) -> str:
    """Replace the marked section of ``readme_text`` by ``generated``."""
    try:
        start = readme_text.index(BEGIN)
        stop = readme_text.index(END) + len(END)
    except ValueError as exc:
        raise SystemExit(f"{README}: generated-section markers not found") from exc
    return readme_text[:start] + generated + readme_text[stop:]


def generated_section(readme_text: str) -> str:
    """The marked section currently in ``readme_text`` (markers included)."""
    start = readme_text.index(BEGIN)
    return readme_text[start:readme_text.index(END) + len(END)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if README.md is stale")
    args = parser.parse_args(argv)
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    current = README.read_text(encoding="utf-8")
    updated = splice(current, render(schema))
    if args.check:
        if updated != current:
            print(f"{README} is out of date; run: python data_schema/render.py", file=sys.stderr)
            return 1
        print(f"{README} is up to date")
        return 0
    if updated != current:
        README.write_text(updated, encoding="utf-8")
        print(f"updated {README}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

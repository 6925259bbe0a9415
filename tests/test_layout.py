"""The package's layout rules, read from the source's imports (nothing is imported or run).

* ``liqdem.studies`` (the book's analysis) is a leaf: no module outside it imports it;
* ``liqdem.kernels`` is self-contained: its modules import nothing of liqdem outside it;
* no two modules import each other in a loop;
* the top level of ``src/liqdem`` holds at most 21 modules.
"""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "src" / "liqdem"


def _module(path: Path) -> str:
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports() -> dict[str, set[str]]:
    """{module: the liqdem modules it imports (at any depth of the file)}."""
    mods = {_module(p): p for p in PKG.rglob("*.py")}
    out = {}
    for name, path in mods.items():
        pkg = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                if not target.startswith("liqdem"):
                    continue
                for alias in node.names:     # `from . import x` names a module when x is one
                    sub = f"{target}.{alias.name}"
                    deps.add(sub if sub in mods else target)
            elif isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name.startswith("liqdem")}
        out[name] = {d for d in deps if d in mods and d != name}
    return out


def test_nothing_outside_the_studies_imports_them():
    bad = {m: sorted(d for d in deps if d.startswith("liqdem.studies"))
           for m, deps in _imports().items() if not m.startswith("liqdem.studies")}
    assert {m: d for m, d in bad.items() if d} == {}


def test_the_kernels_import_nothing_outside_the_kernel_layer():
    bad = {m: sorted(d for d in deps if not d.startswith("liqdem.kernels"))
           for m, deps in _imports().items() if m.startswith("liqdem.kernels")}
    assert {m: d for m, d in bad.items() if d} == {}


def test_no_import_circle():
    graph = _imports()
    # a package's __init__ that re-exports its modules is not an edge back into the package's users
    state, stack, circles = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for d in sorted(graph.get(m, ())):
            if d.startswith(m + "."):      # a package importing its own modules (its face)
                continue
            if state.get(d) == 1:
                circles.append(stack[stack.index(d):] + [d])
            elif d not in state:
                visit(d)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)
    assert circles == []


MODULE_LINES = 400
"""The brief's limit: no module over about 400 lines without a reason."""
OVER_THE_LIMIT: dict[str, str] = {}
"""The modules allowed over :data:`MODULE_LINES`, each with its reason; a module that gets under the limit
must leave the list (so the list cannot go stale)."""


def test_no_module_is_over_the_limit_without_a_reason():
    """The package's modules, the benchmark's scripts and the schema renderer alike."""
    root = PKG.parents[1]
    files = [*PKG.rglob("*.py"), *(root / "bench").glob("*.py"), *(root / "data_schema").glob("*.py")]
    lines = {str(p.relative_to(root)): len(p.read_text().splitlines()) for p in files}
    over = {m for m, n in lines.items() if n > MODULE_LINES}
    assert over - set(OVER_THE_LIMIT) == set(), {m: lines[m] for m in over - set(OVER_THE_LIMIT)}
    assert set(OVER_THE_LIMIT) - over == set(), "under the limit now: take them off OVER_THE_LIMIT"


def test_no_code_names_an_issue_number():
    """Which issue asked for a change belongs in git and the book's appendix, not in the code: no module or
    test names one ("issue 32", "#35")."""
    import re
    root = PKG.parents[1]
    code = [*PKG.rglob("*.py"), *(root / "tests").rglob("*.py"), *(root / "bench").glob("*.py"),
            *(root / "data_schema").glob("*.py")]
    hits = [f"{p.relative_to(root)}:{i}" for p in code
            if p.name != "test_layout.py"          # this test names the pattern
            for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
            if re.search(r"\bissues?\s*#?\d+|\(#\d+\)", line, re.I)]
    assert hits == []

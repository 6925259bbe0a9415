"""`make beyond` rewrites every committed file of book/data/beyond/: none is left that only a past session
could make."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from liqdem.studies.ensemble import ENSEMBLE_FILES

REPO = Path(__file__).resolve().parents[1]


def _dry_run(*args) -> str:
    if shutil.which("make") is None:
        pytest.skip("needs GNU make")
    r = subprocess.run(["make", "-n", "-o", ".venv/.stamp", "-o", ".venv/.env-stamp", *args, "beyond"], cwd=REPO,
                       capture_output=True, text=True, check=True)
    return r.stdout


def _written(text: str) -> set[str]:
    """The book/data/beyond/ file names the dry run's commands write, its shell loops expanded."""
    names = set()
    for var, values, body in re.findall(r"for (\w+) in ([^;]+); do(.*?)done", text, flags=re.S):
        for v in values.split():
            names |= set(re.findall(r"book/data/beyond/([\w.]+)", body.replace(f"${var}", v)))
    outside = re.sub(r"for (\w+) in ([^;]+); do(.*?)done", "", text, flags=re.S)
    names |= set(re.findall(r"book/data/beyond/([\w.]+)", outside))
    if re.search(r"liqdem\.studies\.ensemble .*--out book/data/beyond\b", outside):
        names |= {f"{n}.nc" for n in ENSEMBLE_FILES}
    return names


def test_every_committed_beyond_file_is_written_by_make_beyond():
    """Each committed file is the target of a copy, an --out or the ensemble builder in the recipe; a new
    committed file without a recipe fails here."""
    written = _written(_dry_run())
    for f in sorted((REPO / "book" / "data" / "beyond").iterdir()):
        assert f.name in written, f"book/data/beyond/{f.name}: no command of make beyond writes it"


def test_carry_keeps_the_committed_cases_of_the_copied_campaigns():
    """CARRY=1 adds --carry-from with each copied campaign's own committed file; without it nothing is carried."""
    assert "--carry-from" not in _dry_run()
    assert "--carry-from book/data/beyond/$c.nc" in _dry_run("CARRY=1")

"""Campaign specs: the grid of a campaign, its validation, and the cases it names.

A SPEC file (YAML or TOML) names the grid::

    name: uc1_seeds            # the combined file is OUT/<name>.nc
    out: runs/uc1_seeds        # relative paths are relative to the SPEC file's directory
    grid:                      # lists for any of GRID_NAMES (the knobs with a grid name in
                               # liqdem.knobs: test, seed, scale, q_amp_kpa, mu_prep, boundary, ...)
      test: [UC1]
      seed: [1, 2, 3]
      scale: [ci]
      mu_prep: [0.12, 0.14]
    overrides:                 # optional, fixed for every case: any of OVERRIDES (every knob of
      axial_strain_max: 0.05   # liqdem.knobs with a campaign name, in its unit) or prepare_only

Unlisted grid names take one value: test UC1, seed 1, scale quick, and the preset's value of the
others (those are then not dimensions).  A knob of one protocol (``max_cycles`` of UC1-cyclic,
``axial_strain_max`` of the monotonic tests, ...) is left out of the other's cases; ``q_amp_kpa``
may only be gridded when every gridded test is UC1-cyclic.  Every value is checked against the
knob's range (:mod:`liqdem.knobs`), the same as on the command line and in :func:`liqdem.presets.case`.

A point of the grid is resolved to its case by :meth:`CampaignSpec.case`, without checking its values again,
or maps to the arguments of :func:`liqdem.presets.case` by :func:`case_kwargs`;
``--only NAME=VALUES`` selections of grid points are parsed by :func:`parse_selection`.
Running and combining a campaign: :mod:`liqdem.campaign`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path

from .. import knobs
from ..params import ParameterError
from ..paramspec import shown
from ..presets import DEFAULT_SCALE, DEFAULT_SEED

MAX_CASES = 10_000
"""The most grid points a spec may make (each one a simulation of minutes to hours): a larger grid is
refused before it is expanded, with the count."""
MAX_SPEC_BYTES = 1 << 20
"""The largest spec file read (1 MiB; the committed specs are under 2 KB)."""

GRID_NAMES = knobs.grid_names()
"""The names a grid may hold (:mod:`liqdem.knobs`), in the order of a combined file's dimensions."""
GRID_DEFAULTS = {n: None for n in GRID_NAMES} | {"test": "UC1", "seed": DEFAULT_SEED, "scale": DEFAULT_SCALE}
"""The value of each grid name a spec does not grid: UC1, the case's default seed and scale, and None (the case's
default) for the others."""
OVERRIDES = knobs.override_names() + ("prepare_only",)
"""The names an ``overrides`` mapping may hold: the knobs (:mod:`liqdem.knobs`) and ``prepare_only``
(true: every case is its sample's preparation, nothing is sheared)."""


@dataclass
class CampaignSpec:
    name: str
    out: Path
    grid: dict = field(default_factory=dict)  # gridded names -> tuple of values, GRID_NAMES order
    overrides: dict = field(default_factory=dict)
    samples: Path | None = None  # shared sample folder; None = out/samples

    @property
    def samples_dir(self) -> Path:
        return self.samples if self.samples is not None else self.out / "samples"

    @property
    def n_cases(self) -> int:
        """How many grid points the spec makes (without expanding them)."""
        n = 1
        for v in self.grid.values():
            n *= len(v)
        return n

    def cases(self) -> list[dict]:
        """Every grid point as a dict of all grid names (defaults filled in)."""
        names = list(self.grid)
        out = []
        for values in product(*(self.grid[n] for n in names)):
            pt = dict(GRID_DEFAULTS)
            pt.update(zip(names, values))
            out.append(pt)
        return out

    def case(self, pt: dict):
        """The resolved case of grid point ``pt`` (:func:`liqdem.presets.resolve`): its values were checked
        when the spec was read, so they are not checked again; each is named as the spec names it."""
        from ..presets import resolve
        labels = {n: f"campaign spec: grid.{n}" for n in self.grid}
        labels.update({n: f"campaign spec: overrides.{n}" for n in self.overrides if n != "prepare_only"})
        values = {**pt, **{k: v for k, v in self.overrides.items() if k != "prepare_only"}}
        return resolve(knobs.campaign_given(values, labels))

    def key(self, pt: dict) -> str:
        """Filesystem-safe directory name of a grid point (from its gridded values)."""
        parts = [f"{n}={pt[n]}" for n in (self.grid or {"test": 0})]
        return re.sub(r"[^A-Za-z0-9._=+-]", "_", "__".join(parts))


def _err(field_, msg):
    raise ParameterError(f"campaign spec: {field_}: {msg}")


def _check_value(where: str, name: str, v):
    """A grid or override value as stored (see :func:`liqdem.knobs.check_campaign`), or the error."""
    k = knobs.by_campaign_name()[name]
    if k.declared.integer and (isinstance(v, bool) or not isinstance(v, int)):
        _err(where, knobs.not_a_number(v, "an integer"))
    return knobs.check_campaign(name, v, f"campaign spec: {where}")


def parse_spec(d: dict, base: Path | str = ".") -> CampaignSpec:
    """Validate a spec mapping; relative ``out`` is taken relative to ``base``."""
    if not isinstance(d, dict):
        _err("(top level)", "must be a mapping with name, out and grid")
    unknown = set(d) - {"name", "out", "grid", "overrides", "samples"}
    if unknown:
        _err(", ".join(sorted(unknown)), "unknown field(s); allowed: name, out, grid, overrides, samples")
    name = d.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9._-]+", name):
        _err("name", f"{shown(name)} must be a non-empty string of letters, digits, '.', '_' or '-'")
    if not isinstance(d.get("out"), str) or not d["out"]:
        _err("out", "must be a directory path (string)")
    out = Path(d["out"])
    out = out if out.is_absolute() else Path(base) / out
    samples = d.get("samples")
    if samples is not None:
        if not isinstance(samples, str) or not samples:
            _err("samples", "must be a directory path (string)")
        samples = Path(samples) if Path(samples).is_absolute() else Path(base) / samples
    grid_in = d.get("grid")
    if not isinstance(grid_in, dict) or not grid_in:
        _err("grid", f"must be a non-empty mapping of any of {', '.join(GRID_NAMES)} to lists")
    bad = set(grid_in) - set(GRID_NAMES)
    if bad:
        _err(f"grid.{sorted(bad)[0]}", f"unknown grid name; allowed: {', '.join(GRID_NAMES)}")
    count = 1
    for n in grid_in:
        count *= len(grid_in[n]) if isinstance(grid_in[n], list) else 1
    if count > MAX_CASES:
        _err("grid", f"makes {count} cases ({' x '.join(str(len(v) if isinstance(v, list) else 1) for v in grid_in.values())}); "
                     f"a spec may make at most {MAX_CASES}: split it into several campaigns")
    grid = {}
    for n in (n for n in GRID_NAMES if n in grid_in):
        vals = grid_in[n] if isinstance(grid_in[n], list) else [grid_in[n]]
        _ = vals or _err(f"grid.{n}", "is an empty list")
        vals = tuple(_check_value(f"grid.{n}", n, v) for v in vals)
        _ = len(set(vals)) == len(vals) or _err(f"grid.{n}", f"has repeated values {shown(list(vals))}")
        grid[n] = vals
    if "q_amp_kpa" in grid and any(t != "UC1-cyclic" for t in grid.get("test", (GRID_DEFAULTS["test"],))):
        _err("grid.q_amp_kpa", "applies to UC1-cyclic only; set grid.test to [UC1-cyclic]")
    ov = d.get("overrides") or {}
    _ = isinstance(ov, dict) or _err("overrides", "must be a mapping")
    for k, v in ov.items():
        if k not in OVERRIDES:
            _err(f"overrides.{k}", f"unknown; allowed: {', '.join(OVERRIDES)}")
        if k in grid:
            _err(f"overrides.{k}", "is also in the grid; give it in one place")
        if k == "prepare_only":
            if not isinstance(v, bool):
                _err("overrides.prepare_only", f"{shown(v)} must be true or false")
        else:
            _check_value(f"overrides.{k}", k, v)    # kept as written: the case's configuration is the user's
    return CampaignSpec(name=name, out=out, grid=grid, overrides=dict(ov), samples=samples)


def load_spec(path) -> CampaignSpec:
    """Read a YAML (``.yaml``/``.yml``) or TOML (``.toml``) spec file."""
    path = Path(path)
    if path.is_file() and path.stat().st_size > MAX_SPEC_BYTES:
        raise ParameterError(f"campaign spec {path}: is {path.stat().st_size} bytes; a spec is at most "
                             f"{MAX_SPEC_BYTES} bytes")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ParameterError(f"campaign spec {path}: is not UTF-8 text (byte 0x{raw[exc.start]:02x} at position "
                             f"{exc.start})") from None
    try:
        if path.suffix == ".toml":
            import tomllib
            d = tomllib.loads(text)
        else:
            d = _load_yaml(text)
    except Exception as exc:  # noqa: BLE001 - a syntax error in the user's file
        raise ParameterError(f"campaign spec {path}: cannot be parsed: {str(exc)[:400]}") from None
    return parse_spec(d, base=path.parent)


class SpecYAMLError(ValueError):
    """A YAML construct a campaign spec may not use (an alias, a repeated key)."""


def _load_yaml(text: str):
    """The spec's mapping by PyYAML's safe loader, refusing two things it accepts: anchors and aliases
    (``&a`` / ``*a``: a few hundred bytes of nested aliases expand to billions of values) and a key given
    twice in one mapping (PyYAML keeps the last one silently: ``test: [UC1]`` then ``test: [UC3]`` ran UC3)."""
    import yaml

    class Loader(yaml.SafeLoader):
        def compose_node(self, parent, index):
            if self.check_event(yaml.AliasEvent):
                ev = self.peek_event()
                raise SpecYAMLError(f"line {ev.start_mark.line + 1}: the alias *{ev.anchor} is not allowed in a "
                                    "campaign spec (write the values out)")
            ev = self.peek_event()
            if getattr(ev, "anchor", None):
                raise SpecYAMLError(f"line {ev.start_mark.line + 1}: the anchor &{ev.anchor} is not allowed in a "
                                    "campaign spec (write the values out)")
            return super().compose_node(parent, index)

        def construct_mapping(self, node, deep=False):
            seen = set()
            for k, _ in node.value:
                key = self.construct_object(k, deep=True)
                if key in seen:
                    raise SpecYAMLError(f"line {k.start_mark.line + 1}: the key {shown(key)} is given twice in one "
                                        "mapping (which one was meant?)")
                seen.add(key)
            return super().construct_mapping(node, deep)

    return yaml.load(text, Loader=Loader)


def parse_selection(spec: CampaignSpec, items) -> dict:
    """``--only`` selections (``["test=UC3", "seed=1,2"]``) as {grid name: tuple of values}.

    Each name must be one of the spec's grid names and each value one of its grid values, else a
    :class:`~liqdem.params.ParameterError` names the option and what is allowed."""
    out: dict = {}
    for item in items or ():
        name, eq, text = str(item).partition("=")
        name = name.strip()
        if not eq or not text.strip():
            _err_only(item, "must be NAME=VALUE[,VALUE...]")
        if name not in spec.grid:
            _err_only(item, f"{shown(name)} is not a grid name of this spec (grid: {', '.join(spec.grid)})")
        allowed = spec.grid[name]
        vals = []
        for v in (x.strip() for x in text.split(",")):
            match = [a for a in allowed if str(a) == v or (not isinstance(a, str) and _same_number(a, v))]
            if not match:
                _err_only(item, f"{shown(v)} is not one of the spec's {name} values {', '.join(map(str, allowed))}")
            vals.append(match[0])
        out[name] = tuple(dict.fromkeys(out.get(name, ()) + tuple(vals)))
    return out


def _same_number(a, text: str) -> bool:
    try:
        return float(text) == float(a)
    except ValueError:
        return False


def _err_only(item, msg):
    raise ParameterError(f"--only {item}: {msg}")


def selected(pt: dict, selection: dict) -> bool:
    """Whether grid point ``pt`` lies in ``selection`` (an empty selection holds every point)."""
    return all(pt[n] in v for n, v in selection.items())


def case_kwargs(pt: dict, overrides: dict) -> dict:
    """Arguments of :func:`liqdem.presets.case` for one grid point (SI units; the knobs that do not apply
    to the point's test left out, :func:`liqdem.knobs.campaign_case_kwargs`)."""
    return knobs.campaign_case_kwargs({**pt, **{k: v for k, v in overrides.items() if k != "prepare_only"}})


def as_case(c):
    """``c`` if it is a resolved :class:`~liqdem.presets.Case`, else the case of the arguments
    ``presets.case(**c)`` (the Python API, which checks them)."""
    from ..presets import Case, case
    return c if isinstance(c, Case) else case(**c)


def sample_file_of(spec: CampaignSpec, c) -> Path:
    """The shared sample file (in ``spec.samples_dir``) of the case ``c`` (a case, or its :func:`case_kwargs`)."""
    from ..api import shared_sample_path
    return shared_sample_path(as_case(c), spec.samples_dir)

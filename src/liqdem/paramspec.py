"""Declared parameters: default, unit, allowed values and meaning stated once, beside the field.

A field of a parameter dataclass is declared with :func:`param`, which keeps a :class:`Spec`
(unit, allowed range or choices, whether None is allowed, meaning) in the field's metadata::

    @dataclass(frozen=True)
    class Material(Declared):
        friction: float = param(0.32, "1", ge=0.0, doc="μ, inter-particle friction coefficient")

:class:`Declared`, the base of every parameter dataclass, checks each declared field in
``__post_init__`` (a subclass adds its cross-field rules after ``super().__post_init__()``) and
gives ``replace``.  :func:`check` applies a :class:`Spec` to any value, e.g. a function's
argument; :func:`rows` and :func:`text_table` render the declarations for documentation and
``--help``.  Values are never converted: what is stored is what was passed.

A refused value raises :class:`ParameterError` with one line naming ``Owner.field``, the value
and what is allowed, e.g. ``Material.friction = -0.1 is outside the allowed range [0.0, inf)``.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass
from typing import TypeVar

SPEC_KEY = "liqdem_spec"
"""Key of the :class:`Spec` in a dataclass field's metadata."""


class ParameterError(ValueError):
    """An invalid parameter; the message names the field and the allowed range."""


@dataclass(frozen=True)
class Spec:
    """What one parameter may be.

    With neither ``choices`` nor ``kind`` the value is a finite real number in the interval
    from ``lo`` to ``hi`` (None: unbounded; ``lo_open``/``hi_open``: bound excluded), an integral
    one if ``integer``.  ``choices``: one of these values.  ``kind``: an instance of this type.
    ``optional``: None is allowed too.  ``sequence``: a tuple whose every element obeys the rest.
    """

    unit: str = "1"
    doc: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    integer: bool = False
    choices: tuple | None = None
    kind: type | None = None
    optional: bool = False
    sequence: bool = False

    @property
    def numeric(self) -> bool:
        return self.choices is None and self.kind is None

    def interval(self) -> str:
        """The allowed interval as ``[lo, hi)``-style text (open at an infinite end)."""
        lo_s = "-inf" if self.lo is None else repr(self.lo)
        hi_s = "inf" if self.hi is None else repr(self.hi)
        return (f"{'(' if self.lo_open or self.lo is None else '['}{lo_s}, "
                f"{hi_s}{')' if self.hi_open or self.hi is None else ']'}")

    def _integer_text(self) -> str:
        if self.hi is None and not self.lo_open and self.lo is not None:
            return f"an integer ≥ {self.lo!r}"
        return f"an integer in {self.interval()}"

    def allowed(self) -> str:
        """What is allowed, in words (the "range" column of :func:`rows`)."""
        if self.choices is not None:
            text = "one of " + ", ".join(map(repr, self.choices))
        elif self.kind is not None:
            text = f"a {self.kind.__name__}"
        elif self.integer:
            text = self._integer_text()
        elif self.lo is None and self.hi is None:
            text = "a finite number"
        else:
            text = self.interval()
        if self.sequence:
            text = f"a tuple, each {text}"
        return f"{text} or None" if self.optional else text


def spec(unit: str | None = None, doc: str = "", *, gt=None, ge=None, lt=None, le=None, integer: bool = False,
         choices=None, kind: type | None = None, optional: bool = False, sequence: bool = False) -> Spec:
    """A :class:`Spec` from bounds given as ``gt``/``ge`` (lower, open/closed) and ``lt``/``le`` (upper).

    Bounds are stored as float (as int for an ``integer`` spec), so the messages read ``[0.0, inf)``.
    ``unit`` defaults to ``"1"`` (dimensionless) for a number and to ``""`` for a choice or an object.
    """
    if gt is not None and ge is not None or lt is not None and le is not None:
        raise TypeError("give at most one lower (gt/ge) and one upper (lt/le) bound")
    num = int if integer else float
    if unit is None:
        unit = "1" if choices is None and kind is None else ""
    lo, hi = (gt if ge is None else ge), (lt if le is None else le)
    return Spec(unit=unit, doc=doc, lo=None if lo is None else num(lo), hi=None if hi is None else num(hi),
                lo_open=gt is not None, hi_open=lt is not None, integer=integer,
                choices=None if choices is None else tuple(choices), kind=kind, optional=optional,
                sequence=sequence)


UNRECORDED_DEFAULT = "liqdem_unrecorded_default"
"""Field metadata key: the field is left out of :func:`config_dict` while it holds its default."""


def param(default=dataclasses.MISSING, unit: str | None = None, *, doc: str, factory=dataclasses.MISSING,
          unrecorded_default: bool = False, **rules):
    """A dataclass field with its :class:`Spec`; ``rules`` are those of :func:`spec`.

    ``factory`` (a callable) replaces ``default`` for values that must not be shared.
    ``unrecorded_default``: a knob added after files were written whose default reproduces the model
    without it, bit for bit; :func:`config_dict` leaves it out at its default, so the configurations,
    sample keys and case files written before it existed stay those of the same configuration.
    """
    s = spec(unit, doc, **rules)
    meta = {SPEC_KEY: s, **({UNRECORDED_DEFAULT: True} if unrecorded_default else {})}
    if factory is not dataclasses.MISSING:
        return dataclasses.field(default_factory=factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def config_dict(obj):
    """``dataclasses.asdict(obj)`` without the fields declared ``unrecorded_default`` that hold their default
    (nested dataclasses alike): the form of a configuration stored in files and hashed into keys."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = {}
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            if f.metadata.get(UNRECORDED_DEFAULT) and v == f.default:
                continue
            out[f.name] = config_dict(v)
        return out
    if isinstance(obj, (list, tuple)):
        return type(obj)(config_dict(v) for v in obj)
    if isinstance(obj, dict):
        return {k: config_dict(v) for k, v in obj.items()}
    return copy.deepcopy(obj)


def shown(value, limit: int = 80) -> str:
    """``repr(value)`` for a message, at most ``limit`` characters: a nested or huge value (a YAML alias
    bomb, a list of a million items) is abbreviated without being expanded (:mod:`reprlib`)."""
    import reprlib
    r = reprlib.Repr()
    r.maxlevel, r.maxlist, r.maxtuple, r.maxdict, r.maxset = 3, 6, 6, 4, 4
    r.maxstring = r.maxother = r.maxlong = limit
    text = r.repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _check_number(s: Spec, value, label: str):
    if value is None or isinstance(value, (str, bytes, bool)):
        raise ParameterError(f"{label} must be a number, got {shown(value)}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{label} must be a number, got {shown(value)}") from None
    bad = not math.isfinite(x) or (s.integer and not x.is_integer())
    if s.lo is not None and (x < s.lo or (s.lo_open and x == s.lo)):
        bad = True
    if s.hi is not None and (x > s.hi or (s.hi_open and x == s.hi)):
        bad = True
    if bad and s.integer:
        raise ParameterError(f"{label} = {shown(value)} must be {s._integer_text()}")
    if bad:
        raise ParameterError(f"{label} = {shown(value)} is outside the allowed range {s.interval()}")


def check(s: Spec, value, label: str):
    """Return ``value`` unchanged if ``s`` allows it, else raise :class:`ParameterError` naming ``label``.

    ``label`` names the parameter as the user knows it: ``"Owner.field"`` or, for a function's
    argument, ``"function.argument"``.
    """
    if value is None and s.optional:
        return value
    if s.sequence:
        if not isinstance(value, tuple):
            raise ParameterError(f"{label} must be {s.allowed()}, got {shown(value)}")
        item = dataclasses.replace(s, sequence=False, optional=False)
        for i, v in enumerate(value):
            check(item, v, f"{label}[{i}]")
    elif s.choices is not None:
        if value not in s.choices:
            raise ParameterError(f"{label} = {shown(value)} is not one of {', '.join(map(repr, s.choices))}")
    elif s.kind is not None:
        if not isinstance(value, s.kind):
            raise ParameterError(f"{label} must be {s.allowed()}, got {shown(value)}")
    else:
        _check_number(s, value, label)
    return value


def specs(cls) -> dict[str, Spec]:
    """The :class:`Spec` of every field of the dataclass ``cls`` (or instance), in field order."""
    out = {}
    for f in dataclasses.fields(cls):
        if SPEC_KEY not in f.metadata:
            name = cls.__name__ if isinstance(cls, type) else type(cls).__name__
            raise TypeError(f"{name}.{f.name} is not declared with liqdem.paramspec.param")
        out[f.name] = f.metadata[SPEC_KEY]
    return out


def validate(obj) -> None:
    """Check every declared field of the dataclass instance ``obj`` (labels ``ClassName.field``)."""
    owner = type(obj).__name__
    for name, s in specs(obj).items():
        check(s, getattr(obj, name), f"{owner}.{name}")


def default(cls, name: str):
    """The default value of field ``name`` of dataclass ``cls`` (a factory's product for a factory)."""
    f = next(f for f in dataclasses.fields(cls) if f.name == name)
    return f.default_factory() if f.default is dataclasses.MISSING else f.default


T = TypeVar("T")


class Declared:
    """Base of the parameter dataclasses: every field declared with :func:`param` is checked on
    construction; :meth:`replace` gives a checked copy with some fields changed."""

    def __post_init__(self):
        validate(self)

    def replace(self: T, **changes) -> T:
        return dataclasses.replace(self, **changes)


# ----------------------------------------------------------------------------------- rendering

def fmt(value) -> str:
    """Short exact text of a value: a float in ``%g`` form when that reads back the same."""
    if isinstance(value, float):
        short = f"{value:g}"
        return short if float(short) == value else repr(value)
    if isinstance(value, tuple):
        return "(" + ", ".join(fmt(v) for v in value) + ("," if len(value) == 1 else "") + ")"
    if dataclasses.is_dataclass(value):
        return f"{type(value).__name__}()" if value == type(value)() else repr(value)
    return repr(value) if isinstance(value, str) else str(value)


def rows(cls) -> list[tuple[str, object, str, str, str]]:
    """(name, default, unit, allowed, doc) of every field of the declared dataclass ``cls``."""
    return [(name, default(cls, name), s.unit, s.allowed(), s.doc) for name, s in specs(cls).items()]


def text_table(cls, width: int = 100) -> str:
    """The declarations of ``cls`` as plain text: one line per field, the meaning wrapped below."""
    import textwrap
    lines = [f"{cls.__name__}: {(cls.__doc__ or '').strip().splitlines()[0]}"]
    for name, value, unit, allowed, doc in rows(cls):
        lines.append(f"  {name} = {fmt(value)}  " + (f"[{unit}]  " if unit else "") + allowed)
        lines += textwrap.wrap(doc, width, initial_indent="      ", subsequent_indent="      ")
    return "\n".join(lines)

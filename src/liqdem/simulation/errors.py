"""Errors of a Simulation."""


class NumericalInstability(RuntimeError):
    """The run produced a runaway overlap or a non-finite value; nothing was written."""

"""Checking parsed JSON field by field, so that every error names its file, field path and value.

A ``Field`` is one value of a document together with where it sits (``joints[3].dip``). Its typed
readers (``number``, ``integer``, ``choice``, ...) return the value in Python form or raise
``InputError``. Each reader takes an optional ``default``, returned when the field is absent; a
field that is absent without a default is reported as missing. JSON's ``true``/``false`` are never
numbers, and ``NaN``/``Infinity`` (which Python's ``json`` module accepts) are never valid numbers.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn

import numpy as np

from .errors import MISSING, InputError

__all__ = ["ANY_NUMBER", "Field", "Interval"]


def _number_text(value: float) -> str:
    """``90`` rather than ``90.0`` in messages; ``1e+12`` rather than thirteen digits."""
    if abs(value) >= 1e7:
        return f"{value:g}"
    return str(int(value)) if float(value).is_integer() else repr(float(value))


@dataclass(frozen=True)
class Interval:
    """An interval of allowed numbers; ``None`` for an unbounded end.

    ``str`` gives ``[0, 90]``, ``[0, 360)``; ``problem`` the phrase that follows a value outside it.
    """

    low: float | None = None
    high: float | None = None
    low_closed: bool = True
    high_closed: bool = True

    def __contains__(self, value: float) -> bool:
        above = self.low is None or (value >= self.low if self.low_closed else value > self.low)
        below = self.high is None or (value <= self.high if self.high_closed else value < self.high)
        return above and below

    def __str__(self) -> str:
        low = "-inf" if self.low is None else _number_text(self.low)
        high = "inf" if self.high is None else _number_text(self.high)
        return f"{'[' if self.low_closed else '('}{low}, {high}{']' if self.high_closed else ')'}"

    @property
    def problem(self) -> str:
        if self.low is not None and self.high is None:
            return f"must be {'>=' if self.low_closed else '>'} {_number_text(self.low)}"
        if self.low is None and self.high is not None:
            return f"must be {'<=' if self.high_closed else '<'} {_number_text(self.high)}"
        return f"is not in {self}"


ANY_NUMBER = Interval()


@dataclass(frozen=True)
class Field:
    """The value at ``path`` in the document read from ``source`` (``MISSING`` if absent)."""

    source: str
    path: str
    value: Any

    def fail(self, problem: str, *, show_value: bool = True) -> NoReturn:
        """Raise the ``InputError`` for this field."""
        raise InputError(self.source, self.path, self.value if show_value else MISSING, problem)

    @property
    def missing(self) -> bool:
        return self.value is MISSING

    def _absent(self, default: Any) -> bool:
        """True if the field is absent and ``default`` should be used; fails if it is required."""
        if not self.missing:
            return False
        if default is MISSING:
            self.fail("is missing")
        return True

    # --- containers -----------------------------------------------------------------------

    def child(self, key: str) -> Field:
        """The field ``key`` of this object (call ``mapping`` first)."""
        path = f"{self.path}.{key}" if self.path else key
        return Field(self.source, path, self.value.get(key, MISSING))

    def mapping(self) -> dict:
        """This field as a JSON object."""
        self._absent(MISSING)
        if not isinstance(self.value, dict):
            self.fail("must be an object {...}")
        return self.value

    def only_keys(self, allowed: Collection[str]) -> None:
        """Refuse keys outside ``allowed``, naming the first unknown one (typos must not pass)."""
        for key in self.mapping():
            if key not in allowed:
                close = difflib.get_close_matches(key, list(allowed), n=1)
                hint = f'did you mean "{close[0]}"?' if close else "known keys: " + ", ".join(allowed)
                self.child(key).fail(f"is not a known key ({hint})", show_value=False)

    def items(
        self, *, minimum: int = 0, maximum: int | None = None, what: str = "items", default: Any = MISSING
    ) -> list[Field]:
        """The elements of this JSON list, at least ``minimum`` and at most ``maximum`` of them
        (a list that is too long is refused before any element is looked at)."""
        if self._absent(default):
            return default
        if not isinstance(self.value, list):
            self.fail("must be a list [...]")
        if len(self.value) < minimum:
            self.fail(f"must have at least {minimum} {what}")
        if maximum is not None and len(self.value) > maximum:
            self.fail(
                f"has {len(self.value):,} {what}, more than the {maximum:,} a file may have", show_value=False
            )
        return [Field(self.source, f"{self.path}[{i}]", value) for i, value in enumerate(self.value)]

    # --- scalars --------------------------------------------------------------------------

    def number(
        self, allowed: Interval = ANY_NUMBER, *, default: Any = MISSING, nullable: bool = False
    ) -> Any:
        """A finite number in ``allowed`` as a float (``None`` for JSON null if ``nullable``)."""
        if self._absent(default) or (nullable and self.value is None):
            return default if self.missing else None
        if isinstance(self.value, bool) or not isinstance(self.value, int | float):
            self.fail("must be a number")
        try:
            value = float(self.value)
        except OverflowError:
            self.fail("must be a finite number")
        if not math.isfinite(value):
            self.fail("must be a finite number")
        if value not in allowed:
            self.fail(allowed.problem)
        return value

    def integer(
        self, allowed: Interval = ANY_NUMBER, *, default: Any = MISSING, nullable: bool = False
    ) -> Any:
        """A whole number in ``allowed`` as an int (``2.0`` is accepted as ``2``)."""
        if self._absent(default) or (nullable and self.value is None):
            return default if self.missing else None
        value = self.number(allowed)
        if not value.is_integer():
            self.fail("must be a whole number")
        return int(self.value)

    def boolean(self, *, default: Any = MISSING) -> Any:
        """JSON ``true`` or ``false``."""
        if self._absent(default):
            return default
        if not isinstance(self.value, bool):
            self.fail("must be true or false")
        return self.value

    def text(self, *, default: Any = MISSING) -> Any:
        """A JSON string."""
        if self._absent(default):
            return default
        if not isinstance(self.value, str):
            self.fail("must be a string")
        return self.value

    def choice(self, options: Sequence[Any], *, default: Any = MISSING) -> Any:
        """One of ``options`` (strings compared exactly; numbers must not be booleans)."""
        if self._absent(default):
            return default
        if isinstance(self.value, bool) or self.value not in options:
            listed = ", ".join(str(option) for option in options)
            self.fail(f"is not one of {listed}")
        return self.value

    def vector(self, length: int, *, what: str = "", allowed: Interval = ANY_NUMBER) -> np.ndarray:
        """A list of exactly ``length`` finite numbers in ``allowed``, as a float array (a list of
        another length is refused before its elements are looked at)."""
        if isinstance(self.value, list) and len(self.value) != length:
            suffix = f" ({what})" if what else ""
            self.fail(f"must have {length} numbers{suffix}")
        return np.array([element.number(allowed) for element in self.items()], dtype=float)

"""Option types for argparse that refuse what an option cannot mean: nan, inf, zero or negative numbers.

Each is a factory returning the ``type=`` callable; a refused value becomes argparse's one-line
error naming the option, the value and what is allowed (``argument --rate: 'nan' is not a finite
number; give a number > 0``).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import TypeVar

N = TypeVar("N", int, float)


def _a(word: str) -> str:
    """The indefinite article of ``word``."""
    return "an" if word[0] in "aeiou" else "a"


def _allowed(kind: str, above: float | None, at_least: float | None, at_most: float | None) -> str:
    """What the option takes: ``a positive number``, ``an integer ≥ 0 and ≤ 65535`` …"""
    if above == 0 and at_least is None and at_most is None:
        return f"a positive {kind}"
    bounds = (("> ", above), ("≥ ", at_least), ("≤ ", at_most))
    parts = [f"{sign}{value:g}" for sign, value in bounds if value is not None]
    return " ".join([_a(kind), kind, " and ".join(parts)]).rstrip()


def _number(
    convert: Callable[[str], N], kind: str, above: float | None, at_least: float | None, at_most: float | None
) -> Callable[[str], N]:
    """The ``type=`` callable: ``convert`` the text, refuse what is not finite or out of range."""
    allowed = _allowed(kind, above, at_least, at_most)

    def parse(text: str) -> N:
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {_a(kind)} {kind}; give {allowed}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not a finite {kind}; give {allowed}")
        if (
            (above is not None and not value > above)
            or (at_least is not None and not value >= at_least)
            or (at_most is not None and not value <= at_most)
        ):
            raise argparse.ArgumentTypeError(f"{text!r} is out of range; give {allowed}")
        return value

    return parse


def real(above: float | None = None, at_least: float | None = None) -> Callable[[str], float]:
    """A finite float, optionally ``> above`` or ``≥ at_least``."""
    return _number(float, "number", above, at_least, None)


def integer(above: int | None = None, at_least: int | None = None, at_most: int | None = None) -> Callable[[str], int]:
    """An integer, optionally ``> above``, ``≥ at_least`` and ``≤ at_most``."""
    return _number(int, "integer", above, at_least, at_most)


#: a positive finite number (a rate, a duration, a tolerance, a timeout)
positive = real(above=0.0)
#: a finite number ≥ 0 (a speed, a force)
non_negative = real(at_least=0.0)
#: any finite number
finite = real()

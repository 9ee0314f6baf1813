"""Exact numbers from decimal text.

Every geometric parameter and every ``rho1`` enters the pipeline as the decimal text the user
wrote, and becomes a :class:`fractions.Fraction` without passing through a binary float.

>>> parse_decimal("14.98", "slices[0].rho1")
Fraction(749, 50)
>>> canonical_decimal(parse_decimal("17.00", "rho1"))
'17'
"""
from __future__ import annotations

import re
from fractions import Fraction

from .errors import ConfigError

_DECIMAL = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


def parse_decimal(text: object, key: str) -> Fraction:
    """Turn decimal text (a YAML scalar kept as text, or a Python int/str) into a Fraction.

    ``key`` names the config entry, for the error message. Binary floats are refused: their
    decimal text is already lost.
    """
    if isinstance(text, bool) or isinstance(text, float):
        raise ConfigError(key, text, "must be given as decimal text (a YAML number or a quoted "
                          "string), not as a binary float")
    if isinstance(text, int):
        return Fraction(text)
    if not isinstance(text, str):
        raise ConfigError(key, text, "is not a number")
    s = text.strip()
    if not _DECIMAL.match(s):
        raise ConfigError(key, text, "is not a decimal number (examples: 17, 14.98, 0.05, 1.5e1)")
    return Fraction(s)


def canonical_decimal(x: Fraction) -> str:
    """Shortest exact decimal text of a Fraction whose denominator divides a power of ten.

    This is the form used in paths, so that ``17``, ``17.0`` and ``"17.00"`` name one slice.

    >>> canonical_decimal(Fraction(1, 20))
    '0.05'
    >>> canonical_decimal(Fraction(-3, 2))
    '-1.5'
    """
    if x.denominator == 1:
        return str(x.numerator)
    den = x.denominator
    k = 0
    while den % 10 == 0 or den % 2 == 0 or den % 5 == 0:
        if den % 10 == 0:
            den //= 10
        elif den % 2 == 0:
            den //= 2
        else:
            den //= 5
        k += 1
    if den != 1:
        raise ValueError(f"{x} has no finite decimal expansion")
    # k steps suffice: 10**k is a multiple of the original denominator.
    n = abs(x.numerator) * (10 ** k) // x.denominator
    digits = str(n).rjust(k + 1, "0")
    text = digits[:-k] + "." + digits[-k:]
    text = text.rstrip("0").rstrip(".")
    return ("-" if x < 0 else "") + text


def fraction_text(x: Fraction) -> str:
    """Exact text ``p/q`` (or ``p``) of a rational, as written in artifacts."""
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"

"""Exact numbers from decimal text.

Every geometric parameter and every ``rho1`` enters the pipeline as the decimal text the user
wrote, and becomes a :class:`fractions.Fraction` without passing through a binary float.

>>> parse_decimal("14.98", "slices[0].rho1")
Fraction(749, 50)
>>> canonical_decimal(parse_decimal("17.00", "rho1"))
'17'
>>> canonical_decimal(parse_decimal("1e20", "rho1"))   # 20 trailing zeros: see below
'1e20'
"""
from __future__ import annotations

import numbers
import re
from decimal import Decimal
from fractions import Fraction

from .errors import ConfigError

_DECIMAL = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")
# exponents beyond this are refused: 10**(10**6) alone is a megabyte of digits
MAX_EXPONENT = 1000
# Snakemake refuses a wildcard value that ends with a unit repeated 20 times or more (it takes
# it for a cyclic dependency, ``PeriodicWildcardError``); canonical texts never do
PERIODIC_REPEATS = 20
# a plain decimal longer than this is written in scientific form when that is shorter
LONG_PLAIN = 24
_PERIODIC_END = re.compile(rf"(.+)\1{{{PERIODIC_REPEATS - 1},}}$")


def parse_decimal(text: object, key: str) -> Fraction:
    """Turn an exact number into a Fraction: decimal text (a YAML scalar kept as text, a Python
    string), an int (numpy's integers too), a :class:`decimal.Decimal` or a Fraction (any
    :class:`numbers.Rational`).

    ``key`` names the config entry (or the argument), for the error message. Binary floats
    (Python's and numpy's) are refused: their decimal text is already lost.

    >>> from decimal import Decimal
    >>> parse_decimal(Decimal("14.98"), "rho1")
    Fraction(749, 50)
    >>> parse_decimal(True, "d1")
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'd1' = True is a boolean, not a number (write a decimal such as 17.04)
    """
    if isinstance(text, bool) or type(text).__name__ in ("bool", "bool_"):    # numpy's too
        raise ConfigError(key, text, "is a boolean, not a number (write a decimal such as 17.04)")
    given = text
    if isinstance(text, Decimal):
        text = str(text)                 # its exact decimal text, checked as text below
    elif isinstance(text, numbers.Integral):
        return Fraction(int(text))
    elif isinstance(text, numbers.Rational):
        return Fraction(text.numerator, text.denominator)
    elif isinstance(text, numbers.Real):
        raise ConfigError(key, text, "must be given as decimal text (a YAML number, a quoted "
                          "string), an int, a Decimal or a Fraction, not as a binary float, "
                          f"which does not keep the decimal written{_float_value(text)}")
    if not isinstance(text, str):
        raise ConfigError(key, text, f"is a {type(text).__name__}, not a number (write a "
                          "decimal such as 17.04)")
    s = text.strip()
    m = _DECIMAL.match(s)
    if not m:
        raise ConfigError(key, given, "is not a decimal number (examples: 17, 14.98, 0.05, "
                          "1.5e1)")
    if m.group(3) and abs(int(m.group(3)[1:])) > MAX_EXPONENT:
        raise ConfigError(key, given, f"has an exponent beyond {MAX_EXPONENT}: no manipulator "
                          "needs it (lengths are relative; rescale the geometry)")
    return Fraction(s)


def _float_value(x: numbers.Real) -> str:
    """Why the float ``x`` is refused and what to write instead: `` (as a float, 14.98 is
    exactly 4216495151125627/281474976710656, not 749/50): write it as text, '14.98'``; nothing
    for nan and inf."""
    text = str(x)
    try:
        exact = Fraction(*x.as_integer_ratio())
        meant = Fraction(text)
    except (AttributeError, ValueError, OverflowError, TypeError):
        return ""
    if exact.denominator == 1 and abs(exact) < 10**17:
        return f": write {exact.numerator}"
    if exact != meant and len(str(exact)) <= 80:
        return (f" (as a float, {text} is exactly {exact.numerator}/{exact.denominator}, not "
                f"{meant}): write it as text, '{text}'")
    return f": write it as text, '{text}'"


def is_periodic_text(text: str) -> bool:
    """True when ``text`` ends with a unit repeated :data:`PERIODIC_REPEATS` times or more,
    which Snakemake refuses as a wildcard value.

    >>> is_periodic_text("14.3" + "3" * 19), is_periodic_text("14.3" + "3" * 18)
    (True, False)
    """
    return len(text) >= PERIODIC_REPEATS and _PERIODIC_END.search(text) is not None


def _plain_decimal(x: Fraction) -> str:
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


def _scientific(x: Fraction, plain: str) -> str:
    """``d.ddde±N`` with no trailing zero in the mantissa (``plain``: the plain text of x)."""
    sign = "-" if x < 0 else ""
    body = plain.lstrip("-")
    int_part, _, frac_part = body.partition(".")
    digits = (int_part + frac_part).lstrip("0")
    # position of the decimal point relative to the first significant digit
    exponent = len(int_part) - 1 if int_part != "0" else -(len(frac_part) - len(frac_part.lstrip("0")) + 1)
    digits = digits.rstrip("0") or "0"
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    return f"{sign}{mantissa}e{exponent}"


def canonical_decimal(x: Fraction) -> str:
    """Shortest exact decimal text of a Fraction whose denominator divides a power of ten.

    This is the form used in paths, so that ``17``, ``17.0`` and ``"17.00"`` name one slice.
    A text that Snakemake would refuse in a path (ending in a digit repeated 20 times) or a
    long one is written in scientific form; either form reads back to the same Fraction.

    >>> canonical_decimal(Fraction(1, 20))
    '0.05'
    >>> canonical_decimal(Fraction(-3, 2))
    '-1.5'
    >>> canonical_decimal(Fraction(17, 10**30))
    '1.7e-29'
    """
    plain = _plain_decimal(x)
    if x == 0:
        return plain
    if is_periodic_text(plain) or len(plain) > LONG_PLAIN:
        sci = _scientific(x, plain)
        if is_periodic_text(plain) or len(sci) < len(plain):
            return sci
    return plain


def fraction_text(x: Fraction) -> str:
    """Exact text ``p/q`` (or ``p``) of a rational, as written in artifacts."""
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def exact_text(x: Fraction) -> str:
    """A rational as the decimal a user writes, or ``p/q`` when it has no finite decimal.

    >>> exact_text(Fraction(749, 50)), exact_text(Fraction(1, 3))
    ('14.98', '1/3')
    """
    try:
        return canonical_decimal(x)
    except ValueError:
        return fraction_text(x)

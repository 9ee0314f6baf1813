"""Arguments checked as the config checks them: the library's entry points and the config
validator share these, so a value is refused with the same message wherever it comes from.

>>> leg_length("14.98")
Fraction(749, 50)
"""
from __future__ import annotations

from fractions import Fraction

from .errors import ConfigError
from .exact import parse_decimal
from .geometry import Geometry

METHODS = ("paper", "kernel")          # the routes (config key ``method``): McAree's condition,
                                       # or the kernel's tangency
PRECISION_RANGE = (20, 2000)           # decimal digits of the certified balls
DEFAULT_DIGITS = 90                    # ... of a slice (precision_digits)
SWEEP_DIGITS = 30                      # ... of a sweep's or a study's slices
_UNITS = {"precision_digits": "decimal digits", "digits": "decimal digits",
          "resolution": "pixels per side", "config_resolution": "pixels per side",
          "batches": "jobs", "sweep_batches": "jobs", "geometries": "geometries",
          "slices": "slices per geometry"}


def whole_number(value: object, key: str, lo: int, hi: int) -> int:
    """``value`` (text or int) as a whole number in ``[lo, hi]``; the message says what it
    counts (digits, pixels, jobs ...) by the last part of ``key``."""
    unit = _UNITS.get(key.rsplit(".", 1)[-1], "")
    what = f"a whole number{' of ' + unit if unit else ''} in [{lo}, {hi}]"
    if isinstance(value, bool):
        raise ConfigError(key, value, f"is a boolean: give {what}")
    text = str(value).strip()
    if not text.lstrip("+").isdigit():
        raise ConfigError(key, value, f"must be {what}")
    n = int(text)
    if not lo <= n <= hi:
        raise ConfigError(key, value, f"is out of range: give {what}")
    return n


def leg_length(value: object, key: str = "rho1", allow_zero: bool = False) -> Fraction:
    """A leg length given to a library function: decimal text, int or Fraction (not a binary
    float: ``14.98`` as a float is 4216495151125627/281474976710656, not 749/50), positive.

    >>> leg_length("14.98")
    Fraction(749, 50)
    >>> leg_length(14.98)
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'rho1' = 14.98 must be given as decimal text (a YAML number, a quoted string or a Fraction), not as a binary float
    """
    x = parse_decimal(value, key)
    if x < 0 or (x == 0 and not allow_zero):
        raise ConfigError(key, value, "must be a positive leg length")
    return x


def route_setting(value: object) -> str:
    """A route (``paper`` or ``kernel``, the config key ``method``), checked."""
    if value not in METHODS:
        raise ConfigError("method", value, f"must be one of {', '.join(METHODS)}")
    return value


def digits_setting(value: object, key: str = "precision_digits") -> int:
    """Decimal digits of the certified balls, checked against :data:`PRECISION_RANGE`."""
    return whole_number(value, key, *PRECISION_RANGE)


def geometry_argument(g: object) -> Geometry:
    """A :class:`Geometry` given to a library function (its construction checked it)."""
    if not isinstance(g, Geometry):
        raise ConfigError("geometry", g, "must be a rpr3alg.core.geometry.Geometry (build it with "
                          "Geometry.from_text(name, {'A2x': '15.91', ...}))")
    return g

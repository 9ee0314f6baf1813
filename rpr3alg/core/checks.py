"""Arguments checked as the config checks them: the library's entry points and the config
validator share these, so a value is refused with the same message wherever it comes from.

>>> leg_length("14.98")
Fraction(749, 50)
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from .errors import ConfigError
from .exact import parse_decimal
from .geometry import Geometry

MOTIONS = ("slice", "joint")           # a planned motion: rho1 fixed, or all three legs move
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


@dataclass(frozen=True)
class Limits:
    """The stroke ``[lo, hi]`` of every leg (closed: a leg may reach its end)."""

    lo: Fraction
    hi: Fraction

    def text(self) -> str:
        from .exact import canonical_decimal
        return f"{canonical_decimal(self.lo)}..{canonical_decimal(self.hi)}"

    def contains(self, x: Fraction) -> bool:
        """Strictly inside the stroke."""
        return self.lo < x < self.hi


def stroke_limits(value: object, key: str = "limits") -> Limits | None:
    """Stroke limits from config text ``[lo, hi]`` (None: no limits), checked.

    >>> stroke_limits(["10", "30"]).text()
    '10..30'
    >>> stroke_limits(["30", "10"])
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'limits' = ['30', '10'] must be [rho_min, rho_max] with 0 <= rho_min < rho_max
    """
    if value is None or isinstance(value, Limits):
        return value
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ConfigError(key, value, "must be [rho_min, rho_max] (two leg lengths)")
    lo, hi = (parse_decimal(v, f"{key}[{k}]") for k, v in enumerate(value))
    if not 0 <= lo < hi:
        raise ConfigError(key, value, "must be [rho_min, rho_max] with 0 <= rho_min < rho_max")
    return Limits(lo, hi)


def joint_point(rho1: object, rho2: object, rho3: object, limits: Limits | None,
                motion: object = "slice", key: str = "connect"
                ) -> tuple[Fraction, Fraction, Fraction]:
    """A joint point whose modes are to be joined: positive leg lengths, strictly inside the
    strokes (a motion within them starts there); ``motion: joint`` needs strokes with
    ``rho_min > 0`` (``rho1`` is then a coordinate of the configuration space).

    >>> joint_point("14.98", "20", "31", Limits(Fraction(10), Fraction(30)))
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'connect.rho3' = '31' must lie strictly inside the strokes [10..30] (a motion within them starts there)
    """
    from .exact import canonical_decimal
    if motion not in MOTIONS:
        raise ConfigError(f"{key}.motion", motion, f"must be one of {', '.join(MOTIONS)}")
    rho = tuple(leg_length(x, f"{key}.{k}") for x, k in ((rho1, "rho1"), (rho2, "rho2"),
                                                         (rho3, "rho3")))
    if limits is not None:
        for x, k in zip(rho, ("rho1", "rho2", "rho3")):
            if not limits.contains(x):
                raise ConfigError(f"{key}.{k}", canonical_decimal(x),
                                  f"must lie strictly inside the strokes [{limits.text()}] "
                                  "(a motion within them starts there)")
    if motion == "joint" and (limits is None or limits.lo <= 0):
        raise ConfigError(f"{key}.limits", None if limits is None else limits.text(),
                          "must be given, with rho_min > 0, for motion: joint (all three legs "
                          "move within them)")
    return rho

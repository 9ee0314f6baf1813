"""Arguments checked as the config checks them: the library's entry points and the config
validator share these, so a value is refused with the same message wherever it comes from.

>>> leg_length("14.98")
Fraction(749, 50)
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from .errors import ConfigError
from .exact import PERIODIC_REPEATS, canonical_decimal, fraction_text, is_periodic_text, parse_decimal
from .geometry import PARAMETERS, Geometry

MOTIONS = ("slice", "joint")           # a planned motion: rho1 fixed, or all three legs move
METHODS = ("paper", "kernel")          # the routes (config key ``method``): McAree's condition,
                                       # or the kernel's tangency
PRECISION_RANGE = (20, 2000)           # decimal digits of the certified balls
DEFAULT_DIGITS = 90                    # ... of a slice (precision_digits)
SWEEP_DIGITS = 30                      # ... of a sweep's or a study's slices
# results/studies/ holds the studies, results/design/ the design maps
RESERVED_GEOMETRY_NAMES = ("studies", "design")
MAX_NAME_LENGTH = 64                   # a geometry name is a folder name
MAX_RHO1_TEXT = 64                     # ... and so is a slice's rho1 (rho1_<text>)
MAX_SWEEP_SLICES = 1_000_000
def whole_number(value: object, key: str, lo: int, hi: int, unit: str = "") -> int:
    """``value`` (text or int) as a whole number in ``[lo, hi]``; the message says what it
    counts (``unit``: digits, pixels, jobs ...; the config contract's unit of ``key``). The one
    parser of the config's whole numbers: a float literal (``1e2``, ``100.0``, which YAML and
    JSON read as floats) is refused saying the whole number to write.

    >>> whole_number("1e2", "precision_digits", 20, 2000, "decimal digits")
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'precision_digits' = '1e2' is a float literal (YAML and JSON read 1e2 as a float, not a whole number): write 100, a whole number of decimal digits in [20, 2000]
    """
    what = f"a whole number{' of ' + unit if unit else ''} in [{lo}, {hi}]"
    if isinstance(value, bool):
        raise ConfigError(key, value, f"is a boolean: give {what}")
    text = str(value).strip()
    if not (text.lstrip("+").isdigit() and text.isascii()):
        if "." in text or "e" in text.lower():
            # YAML and JSON read 1e2 and 100.0 as floats: the user meant a whole number
            try:
                x = parse_decimal(text, key)
            except ConfigError:
                x = None
            if x is not None and x.denominator == 1:
                n = x.numerator
                raise ConfigError(key, value, f"is a float literal (YAML and JSON read {text} as "
                                  "a float, not a whole number): " +
                                  (f"write {n}, {what}" if lo <= n <= hi else
                                   f"that is {n}, out of range: give {what}"))
        raise ConfigError(key, value, f"must be {what}")
    n = int(text)
    if not lo <= n <= hi:
        raise ConfigError(key, value, f"is out of range: give {what}")
    return n


def leg_length(value: object, key: str = "rho1", allow_zero: bool = False) -> Fraction:
    """A leg length given to a library function: an exact number (decimal text, an int, a
    Decimal, a Fraction; not a binary float: ``14.98`` as a float is
    4216495151125627/281474976710656, not 749/50), positive.

    >>> leg_length("14.98")
    Fraction(749, 50)
    >>> leg_length(14.98)
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'rho1' = 14.98 must be given as decimal text (a YAML number, a quoted string), an int, a Decimal or a Fraction, not as a binary float, which does not keep the decimal written (as a float, 14.98 is exactly 4216495151125627/281474976710656, not 749/50): write it as text, '14.98'
    """
    x = parse_decimal(value, key)
    if x < 0 or (x == 0 and not allow_zero):
        raise ConfigError(key, value, "must be a positive leg length")
    return x


def geometry_name(name: object, key: str | None = None) -> str:
    """A geometry name, checked: it names the folder ``results/NAME/`` and is a Snakemake
    wildcard, so nothing but letters, digits, ``-`` and ``_`` (no ``/``, no ``..``). ``key``:
    the argument or config key the message names (default ``geometries.NAME``).

    >>> geometry_name("../../escape", "name")
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'name' = '../../escape' must be a name of letters (ASCII), digits, '-' and '_' (it is used in paths)
    """
    shown = name if not isinstance(name, str) or len(name) <= 40 else \
        f"{name[:20]}...({len(name)} characters)"
    key = f"geometries.{shown}" if key is None else key
    if not isinstance(name, str) or not name or not name.replace("_", "").replace("-", "").isalnum() \
            or not name.isascii():
        raise ConfigError(key, shown, "must be a name of letters (ASCII), digits, '-' and '_' (it "
                          "is used in paths)")
    if name in RESERVED_GEOMETRY_NAMES:
        raise ConfigError(key, shown, f"is reserved (results/{name}/ holds the "
                          f"{'studies' if name == 'studies' else 'design maps'}): choose another "
                          "name")
    if name.startswith("-"):
        raise ConfigError(key, shown, "must not start with '-' (it would read as an option)")
    if len(name) > MAX_NAME_LENGTH:
        raise ConfigError(key, shown, f"is {len(name)} characters long: give at most "
                          f"{MAX_NAME_LENGTH} (it is a folder name)")
    if is_periodic_text(name):
        raise ConfigError(key, shown, f"ends with a character or pattern repeated "
                          f"{PERIODIC_REPEATS} times or more, which Snakemake refuses in paths "
                          "(it takes it for a cyclic dependency): choose another name")
    return name


def _shown(value: object) -> object:
    """A value for a message: a Fraction as the decimal (or ``p/q``) it is, not its repr."""
    if isinstance(value, Fraction):
        try:
            return canonical_decimal(value)
        except ValueError:
            return fraction_text(value)
    return value


def decimal_value(value: object, key: str) -> Fraction:
    """An exact number that is written as a decimal in the results (a slice's folder, a
    record): :func:`parse_decimal`, and a finite decimal expansion (``Fraction(1, 3)`` has
    none)."""
    x = parse_decimal(value, key)
    try:
        canonical_decimal(x)
    except ValueError:
        raise ConfigError(key, _shown(value), "has no finite decimal expansion, and is written "
                          "as a decimal in the results: give a decimal (14.98, 0.05, ...)") from None
    return x


def slice_rho1(value: object, key: str = "rho1") -> Fraction:
    """The ``rho1`` of a slice: a positive leg length, a decimal short enough to name the
    slice's folder ``rho1_<text>``."""
    rho1 = decimal_value(value, key)
    if rho1 <= 0:
        raise ConfigError(key, _shown(value), "must be a positive leg length")
    text = canonical_decimal(rho1)
    if len(text) > MAX_RHO1_TEXT:
        raise ConfigError(key, _shown(value), f"is written with {len(text)} characters in its "
                          f"slice's folder name (rho1_{text[:12]}...): round it to at most "
                          f"{MAX_RHO1_TEXT}")
    return rho1


def rho1_interval(start: object, stop: object, step: object = None,
                  keys: tuple[str, str, str] = ("from", "to", "step")) -> tuple[Fraction, ...]:
    """A range of ``rho1`` (a sweep's ``from, to, step``, a proof's ``from, to`` without
    ``step``), checked before any work, wherever it comes from: decimals, a positive ``from``
    below ``to`` (a range of one value, or none, would be proved vacuously), a positive
    ``step`` giving at most :data:`MAX_SWEEP_SLICES` slices. ``keys`` name the three in the
    messages (``sweeps[0].rho1.from``, ...; a function's argument names).

    >>> rho1_interval("50", "0.05", keys=("start", "stop", "step"))
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'start' = '50' must be below stop (0.05)
    """
    k_from, k_to, k_step = keys
    lo, hi = decimal_value(start, k_from), decimal_value(stop, k_to)
    st = None if step is None else decimal_value(step, k_step)
    if st is not None and st <= 0:
        raise ConfigError(k_step, _shown(step), "must be positive")
    if lo <= 0:
        raise ConfigError(k_from, _shown(start), "must be a positive leg length")
    f, t = (k.rsplit(".", 1)[-1] for k in (k_from, k_to))
    if lo >= hi:
        raise ConfigError(k_from, _shown(start), f"must be below {t} ({_shown(hi)})" + (
            "" if lo > hi else f": {f} = {t} is a single slice, not a range (analyse it as a "
            "slice, or widen the range)"))
    if st is None:
        return lo, hi
    count = int((hi - lo) // st) + 1
    if count > MAX_SWEEP_SLICES:
        raise ConfigError(k_step, _shown(step), f"gives {count} slices; at most "
                          f"{MAX_SWEEP_SLICES}")
    return lo, hi, st


def route_setting(value: object, method: object = None) -> str:
    """A route (``paper`` or ``kernel``, the config key ``route``), checked. A library call may
    give ``method`` (the route's older name) instead of a route other than the default
    ``paper``; the error then names ``method``, the spelling used."""
    key = "route"
    if method is not None:
        if value != METHODS[0] and value != method:
            raise ConfigError(key, value, f"and method = {method!r} are one argument (method is "
                              "its older name): give route only")
        value, key = method, "method"
    if value not in METHODS:
        raise ConfigError(key, value, f"must be one of {', '.join(METHODS)}")
    return value


#: the relative gap ``r_hi / r_lo - 1`` allowed to the two-sided bounds of the joint limits
TOLERANCE_RANGE = (Fraction(1, 10 ** 12), Fraction(1, 10))


def tolerance_argument(value: object, key: str = "tolerance") -> Fraction:
    """The relative tolerance ``r_hi / r_lo - 1`` of the joint limits: decimal text
    (``"1e-6"``), a Fraction or a Decimal, in :data:`TOLERANCE_RANGE`.

    >>> tolerance_argument("1e-6")
    Fraction(1, 1000000)
    """
    x = parse_decimal(value, key)
    lo, hi = TOLERANCE_RANGE
    if not lo <= x <= hi:
        raise ConfigError(key, value, f"must lie in [{float(lo):g}, {float(hi):g}] (the bounds' "
                          "relative gap: 1e-6 by default)")
    return x


def digits_setting(value: object, key: str = "precision_digits") -> int:
    """Decimal digits of the certified balls, checked against :data:`PRECISION_RANGE`."""
    return whole_number(value, key, *PRECISION_RANGE, "decimal digits")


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


#: the design parameters a design map may vary (those of :class:`Geometry`)
DESIGN_PARAMETERS = PARAMETERS
MAX_MAP_DESIGNS = 100_000              # designs of one map (each a few seconds of analysis)


@dataclass(frozen=True)
class DesignAxis:
    """One varied design parameter of a design map: ``count`` designs from ``lo`` to ``hi``,
    equally spaced (exact rationals)."""

    name: str
    lo: Fraction
    hi: Fraction
    count: int

    def values(self) -> list[Fraction]:
        """The parameter's values on the grid, exact.

        >>> DesignAxis("d2", Fraction(10), Fraction(11), 3).values()
        [Fraction(10, 1), Fraction(21, 2), Fraction(11, 1)]
        """
        if self.count == 1:
            return [self.lo]
        return [self.lo + (self.hi - self.lo) * k / (self.count - 1) for k in range(self.count)]

    def as_json(self) -> list:
        return [self.name, fraction_text(self.lo), fraction_text(self.hi), self.count]


def design_axes(vary: object, key: str = "vary") -> tuple[DesignAxis, ...]:
    """The varied parameters of a design map, checked: ``{PARAM: [from, to, count]}`` with one
    or two of :data:`DESIGN_PARAMETERS`, ``from < to`` (decimals or exact rationals) and a
    whole ``count`` of at least 2 designs along the axis.

    >>> design_axes({"d2": ["10", "25", 31]})[0].values()[1]
    Fraction(21, 2)
    >>> design_axes({"d7": [1, 2, 3]})
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'vary.d7' = [1, 2, 3] is not a design parameter (vary one or two of A2x, A3x, A3y, d1, d2, d3)
    """
    if not isinstance(vary, dict) or not 1 <= len(vary) <= 2:
        raise ConfigError(key, vary, "must map one or two design parameters to [from, to, "
                          "count] (e.g. {d2: [10, 25, 31], d3: [15, 30, 31]})")
    axes = []
    for name, spec in vary.items():
        k = f"{key}.{name}"
        if name not in DESIGN_PARAMETERS:
            raise ConfigError(k, spec, "is not a design parameter (vary one or two of "
                              f"{', '.join(DESIGN_PARAMETERS)})")
        if not isinstance(spec, (list, tuple)) or len(spec) != 3:
            raise ConfigError(k, spec, "must be [from, to, count]: the parameter's range and "
                              "the number of designs along it")
        lo, hi = (parse_decimal(v, f"{k}[{i}]") for i, v in enumerate(spec[:2]))
        if lo >= hi:
            raise ConfigError(f"{k}[0]", _shown(lo), f"must be below {_shown(hi)} (the range "
                              f"of {name})")
        axes.append(DesignAxis(name, lo, hi, whole_number(spec[2], f"{k}[2]", 2, 1001,
                                                          "designs along the axis")))
    total = 1
    for a in axes:
        total *= a.count
    if total > MAX_MAP_DESIGNS:
        raise ConfigError(key, vary, f"gives {total} designs; at most {MAX_MAP_DESIGNS} in one "
                          "map (split it, or take fewer designs along an axis)")
    return tuple(axes)


DEFAULT_MAP_TOLERANCE = "1e-6"     # a design map's boundaries: their relative width


@dataclass(frozen=True)
class DesignMap:
    """A design map: the ``base`` geometry, the varied ``axes`` (one or two), the range
    ``[start, stop]`` of ``rho1`` of every design, the boundaries' relative ``tolerance``
    (``boundaries``: located or not) and the balls' ``digits``."""

    name: str
    base: Geometry
    axes: tuple[DesignAxis, ...]
    start: Fraction
    stop: Fraction
    tolerance: Fraction = Fraction(1, 10**6)
    boundaries: bool = True
    digits: int = SWEEP_DIGITS

    def cells(self) -> list[tuple[tuple[int, ...], dict[str, Fraction]]]:
        """The grid's designs in order (the first axis slowest): ``(index, values)``."""
        out: list[tuple[tuple[int, ...], dict[str, Fraction]]] = [((), {})]
        for a in self.axes:
            out = [(ix + (k,), {**vals, a.name: v}) for ix, vals in out
                   for k, v in enumerate(a.values())]
        return out

    def as_json(self) -> dict:
        """The map as its stages read it (exact text)."""
        return {"name": self.name, "geometry": {"name": self.base.name, **self.base.as_text()},
                "vary": [a.as_json() for a in self.axes],
                "rho1": [fraction_text(self.start), fraction_text(self.stop)],
                "tolerance": fraction_text(self.tolerance), "boundaries": self.boundaries,
                "digits": self.digits}


def design_map_argument(name: object, base: object, vary: object, rho1: object,
                        tolerance: object = DEFAULT_MAP_TOLERANCE, boundaries: object = True,
                        digits: object = SWEEP_DIGITS, key: str = "") -> DesignMap:
    """A design map checked as the config checks a ``design_maps:`` entry (``key``: the
    entry's key in the messages, ``design_maps[0]``; empty for a library call, whose messages
    name the arguments).

    >>> g = Geometry("paper", A2x="15.91", A3x=0, A3y=10, d1="17.04", d2="16.54", d3="20.84")
    >>> m = design_map_argument("d2", g, {"d2": ["10", "25", 4]}, ["0.05", "50"])
    >>> [canonical_decimal(v["d2"]) for _, v in m.cells()]
    ['10', '15', '20', '25']
    >>> design_map_argument("d2", g, {"d2": ["10", "25", 4]}, ["50", "0.05"])
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.ConfigError: config key 'rho1[0]' = '50' must be below rho1[1] (0.05)
    """
    at = (key + ".") if key else ""
    name = geometry_name(name, f"{at}name")
    base = geometry_argument(base)
    axes = design_axes(vary, f"{at}vary")
    if not isinstance(rho1, (list, tuple)) or len(rho1) != 2:
        raise ConfigError(f"{at}rho1", rho1, "must be [from, to]: the range of rho1 of every "
                          "design")
    start, stop = rho1_interval(rho1[0], rho1[1], keys=(f"{at}rho1[0]", f"{at}rho1[1]", ""))
    if not isinstance(boundaries, bool):
        raise ConfigError(f"{at}boundaries", boundaries, "must be true or false")
    return DesignMap(name, base, axes, start, stop,
                     tolerance_argument(tolerance, f"{at}tolerance"), boundaries,
                     digits_setting(digits, f"{at}digits"))

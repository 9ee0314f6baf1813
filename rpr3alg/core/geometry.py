"""The 3-RPR manipulator: base joints, platform triangle, and the slice parametrisation.

Base joints ``A1 = (0, 0)``, ``A2 = (A2x, 0)``, ``A3 = (A3x, A3y)``; platform sides
``d1 = |B1B2|``, ``d2 = |B2B3|``, ``d3 = |B3B1|``. In a slice of fixed ``rho1`` a configuration
is ``(alpha, theta1)``: ``B1 = rho1 (cos theta1, sin theta1)``, ``B2 = B1 + d1 (cos a, sin a)``,
``B3 = B1 + R(alpha) (p, h)`` with ``p = (d1^2 + d3^2 - d2^2) / (2 d1)`` and ``h >= 0`` the
altitude of the platform from ``B3`` (the paper's intermediate parameter, step 3).

>>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
...                                  "d1": "17.04", "d2": "16.54", "d3": "20.84"})
>>> g.p
Fraction(375913, 28400)
>>> g.is_flat
False
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from .errors import GeometryError
from .exact import exact_text, fraction_text, parse_decimal

PARAMETERS = ("A2x", "A3x", "A3y", "d1", "d2", "d3")


_text = exact_text      # a rational as the decimal a user wrote (or p/q if it has none)


@dataclass(frozen=True)
class Geometry:
    """A 3-RPR geometry with exact rational parameters.

    >>> Geometry("g", A2x="15.91", A3x=0, A3y=10, d1="-1", d2=1, d3=1)
    Traceback (most recent call last):
    ...
    rpr3alg.core.errors.GeometryError: config key 'geometries.g.d1' = '-1' must be a positive length
    """

    name: str
    A2x: Fraction
    A3x: Fraction
    A3y: Fraction
    d1: Fraction
    d2: Fraction
    d3: Fraction

    @classmethod
    def from_text(cls, name: str, values: Mapping[str, object]) -> "Geometry":
        """Build and check a geometry from decimal text; errors name ``geometries.<name>.<key>``."""
        missing = [k for k in PARAMETERS if k not in values]
        if missing:
            raise GeometryError(f"geometries.{name}", dict(values),
                                f"lacks the parameter(s) {', '.join(missing)}")
        unknown = sorted(set(values) - set(PARAMETERS))
        if unknown:
            raise GeometryError(f"geometries.{name}.{unknown[0]}", values[unknown[0]],
                                f"is not a geometry parameter (expected {', '.join(PARAMETERS)})")
        return cls(name=name, **{k: values[k] for k in PARAMETERS})

    def __post_init__(self) -> None:
        """Parameters as exact rationals (decimal text, an int, a Decimal or a Fraction; a
        binary float is refused as in the config: :func:`parse_decimal`), then :meth:`check`: a ``Geometry(...)`` built directly is
        checked like one of the config."""
        if not isinstance(self.name, str) or not self.name:
            raise GeometryError("geometries", self.name, "needs a name (a non-empty string)")
        for k in PARAMETERS:
            object.__setattr__(self, k, parse_decimal(getattr(self, k),
                                                      f"geometries.{self.name}.{k}"))
        self.check()

    def check(self) -> None:
        """Raise :class:`GeometryError` unless this is a manipulator that can be assembled."""
        key = f"geometries.{self.name}"
        for k in ("d1", "d2", "d3"):
            if getattr(self, k) <= 0:
                raise GeometryError(f"{key}.{k}", _text(getattr(self, k)),
                                    "must be a positive length")
        sides = {"d1": self.d1, "d2": self.d2, "d3": self.d3}
        for k, v in sides.items():
            others = sum(sides.values()) - v
            if v > others:
                raise GeometryError(f"{key}.{k}", _text(v), "violates the triangle inequality: "
                                    "the platform side is longer than the other two together "
                                    f"({_text(others)}), so the platform cannot close")
        if self.A2x == 0:
            raise GeometryError(f"{key}.A2x", "0", "makes the base points A1 and A2 coincide")
        if self.A3y == 0:
            raise GeometryError(f"{key}.A3y", "0", "makes the base collinear (A1, A2, A3 on the "
                                "x-axis); give A3 off the line A1A2")

    @property
    def p(self) -> Fraction:
        """Abscissa of ``B3`` along ``B1B2`` in the platform frame."""
        return (self.d1 ** 2 + self.d3 ** 2 - self.d2 ** 2) / (2 * self.d1)

    @property
    def h2(self) -> Fraction:
        """Square of the altitude ``h`` (rational; ``h`` itself is not)."""
        return self.d3 ** 2 - self.p ** 2

    @property
    def is_flat(self) -> bool:
        """True when the platform is a segment (``h = 0``), like the paper's second geometry."""
        return self.h2 == 0

    def as_text(self) -> dict[str, str]:
        """Exact parameters as ``p/q`` text, for sidecars."""
        return {k: fraction_text(getattr(self, k)) for k in PARAMETERS}

    def values(self) -> dict[str, Fraction]:
        return {k: getattr(self, k) for k in PARAMETERS}


def congruent_turn(g: Geometry) -> int | None:
    """The orientation ``alpha0`` (0 or 180 degrees) at which the platform is the base
    translated (``B_k - B1 = A_k - A1`` for ``k = 2, 3``: base and platform directly congruent,
    vertex for vertex), or None.

    In the slice frame ``B2 - B1 = R(alpha) (d1, 0)``, ``B3 - B1 = R(alpha) (p, h)`` with
    ``h > 0``: that is ``(A2x, A3x, A3y) = (d1, p, h)`` (``alpha0 = 0``) or ``(-d1, -p, -h)``
    (``alpha0 = 180``). A mirror image (``A3y = -h`` with ``A2x = d1``) is no such design.

    >>> congruent_turn(Geometry.from_text("c", {"A2x": "4", "A3x": "0", "A3y": "3",
    ...                                         "d1": "4", "d2": "5", "d3": "3"}))
    0

    (:func:`rpr3alg.steps.derive.degenerate_design` says what the algorithm does about it.)
    """
    if g.A3y ** 2 != g.h2:
        return None
    if (g.A2x, g.A3x) == (g.d1, g.p) and g.A3y > 0:
        return 0
    if (g.A2x, g.A3x) == (-g.d1, -g.p) and g.A3y < 0:
        return 180
    return None


def mirror_congruent(g: Geometry) -> bool:
    """Whether the base is the platform's mirror image, vertex for vertex (``(A2x, A3x, A3y) =
    (d1, p, -h)`` or ``(-d1, -p, h)``): then ``R(alpha) b_k - a_k`` are images of ``a_k`` by
    ``R S - I`` (``S`` a reflection), singular at every ``alpha``, and the linear system for
    ``B1`` that the direct kinematics solves is singular whatever the orientation.

    >>> mirror_congruent(Geometry.from_text("m", {"A2x": "4", "A3x": "0", "A3y": "-3",
    ...                                           "d1": "4", "d2": "5", "d3": "3"}))
    True
    """
    if g.A3y ** 2 != g.h2:
        return False
    return ((g.A2x, g.A3x) == (g.d1, g.p) and g.A3y < 0) or \
        ((g.A2x, g.A3x) == (-g.d1, -g.p) and g.A3y > 0)

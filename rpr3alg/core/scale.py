"""The length scale of a slice, exactly: powers of ten, outward rational bounds, the reach.

The problem is homogeneous in lengths: scaling all of ``A2x, A3x, A3y, d1, d2, d3, rho1`` by
``s`` leaves the singular curve in ``(alpha, theta1)`` unchanged and scales the joint curve by
``s``. The float code therefore works in units of :func:`length_scale` (an exact power of ten),
so that its quantities are of order one whatever the lengths.

>>> floor_log10(Fraction(999, 10)), floor_log10(Fraction(1, 1000))
(1, -3)
>>> round_outward(Fraction("50.33"), Fraction(1), up=True), one_significant(Fraction("0.053"))
(Fraction(51, 1), Fraction(1, 20))
"""
from __future__ import annotations

import math
from fractions import Fraction

from .geometry import Geometry


def floor_log10(x: Fraction) -> int:
    """``floor(log10(x))`` for a positive rational, exactly."""
    x = Fraction(x)
    if x <= 0:
        raise ValueError("floor_log10 needs a positive number")
    k = len(str(x.numerator)) - len(str(x.denominator))
    while Fraction(10) ** k > x:
        k -= 1
    while Fraction(10) ** (k + 1) <= x:
        k += 1
    return k


def length_scale(g: Geometry, rho1: Fraction) -> Fraction:
    """The power of ten nearest (in ratio) to the largest length of the slice: the unit of the
    float work.

    >>> from rpr3alg.core.geometry import Geometry
    >>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
    ...                                  "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    >>> length_scale(g, Fraction(17)), length_scale(g, Fraction(100))
    (Fraction(10, 1), Fraction(100, 1))
    """
    x = max(abs(Fraction(rho1)), abs(g.A2x), abs(g.A3x), abs(g.A3y), g.d1, g.d2, g.d3)
    k = floor_log10(x)
    # nearest in ratio: 10^(k+1) when x >= 10^(k + 1/2), i.e. x^2 >= 10^(2k+1)
    return Fraction(10) ** (k + 1 if x * x >= Fraction(10) ** (2 * k + 1) else k)


def sqrt_bounds(q: Fraction, digits: int = 20) -> tuple[Fraction, Fraction]:
    """Rationals ``lo <= sqrt(q) <= hi``, ``hi - lo`` below ``10^-digits sqrt(q)`` (relative:
    the same at every scale); ``lo == hi`` when ``q`` is a square.

    >>> sqrt_bounds(Fraction(100))
    (Fraction(10, 1), Fraction(10, 1))
    >>> lo, hi = sqrt_bounds(Fraction(2)); lo * lo < 2 < hi * hi
    True
    """
    q = Fraction(q)
    if q < 0:
        raise ValueError("sqrt_bounds needs q >= 0")
    if q == 0:
        return Fraction(0), Fraction(0)
    x = q.numerator * q.denominator          # sqrt(q) = sqrt(x) / denominator
    e = max(0, -(-(2 * digits + 2 - len(str(x))) // 2))
    big = x * 10 ** (2 * e)
    r = math.isqrt(big)
    den = q.denominator * 10 ** e
    return Fraction(r, den), Fraction(r if r * r == big else r + 1, den)


def round_outward(x: Fraction, grain: Fraction, up: bool) -> Fraction:
    """``x`` rounded to a multiple of ``grain``, up (``up``) or down."""
    n = x / grain
    k = math.ceil(n) if up else math.floor(n)
    return k * grain


def one_significant(x: Fraction) -> Fraction:
    """``x > 0`` rounded to one significant decimal digit (half up)."""
    grain = Fraction(10) ** floor_log10(x)
    k = math.floor(x / grain + Fraction(1, 2))
    return k * grain


def decimals_for(scale: Fraction, digits: int = 12) -> int:
    """Decimal places for display columns of lengths of this scale: ``digits`` places at scale
    one or above, more below (so lengths of 1e-30 keep their digits), fewer for huge scales
    (where ``x * 10^digits`` would overflow a float).

    >>> decimals_for(Fraction(10)), decimals_for(Fraction(1, 10**30)), decimals_for(10**280)
    (12, 42, -268)
    """
    k = floor_log10(Fraction(scale))
    return digits - k if k < 0 or k > 250 else digits


def _distance_range(a_lo: Fraction, a_hi: Fraction, r_in: Fraction, r_out: Fraction
                    ) -> tuple[Fraction, Fraction]:
    """Outward bounds of the distances from a point at ``|A|`` in ``[a_lo, a_hi]`` from the
    origin to the points of the annulus ``r_in <= |X| <= r_out``."""
    return max(Fraction(0), r_in - a_hi, a_lo - r_out), a_hi + r_out


def slice_reach(g: Geometry, rho1: Fraction) -> tuple[Fraction, Fraction, Fraction, Fraction]:
    """``(rho2_min, rho2_max, rho3_min, rho3_max)``: exact (outward rational) bounds of the leg
    lengths reachable in the slice ``rho1``, without margin.

    ``B2 = B1 + d1 e(alpha)`` with ``|B1| = rho1`` sweeps the annulus of radii ``|rho1 - d1|``
    and ``rho1 + d1`` about ``A1``, so ``rho2`` ranges over the distances from ``A2`` to it;
    likewise ``B3`` (``|B1B3| = d3``) and ``rho3`` from ``A3``.
    """
    rho1 = Fraction(rho1)
    a2 = abs(g.A2x)
    r2 = _distance_range(a2, a2, abs(rho1 - g.d1), rho1 + g.d1)
    a3_lo, a3_hi = sqrt_bounds(g.A3x ** 2 + g.A3y ** 2)
    r3 = _distance_range(a3_lo, a3_hi, abs(rho1 - g.d3), rho1 + g.d3)
    return r2 + r3


def default_box(g: Geometry, rho1: Fraction) -> tuple[Fraction, Fraction, Fraction, Fraction]:
    """The default raster box ``(rho2_min, rho2_max, rho3_min, rho3_max)`` of the slice: the
    leg lengths reachable in it (:func:`slice_reach`, exact), widened by 5% of the
    larger width, clipped at 0 and rounded outward to a hundredth of the power of ten of that
    width (short decimals, the same digits at every scale).

    >>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
    ...                                  "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    >>> [str(x) for x in default_box(g, Fraction("14.98"))]
    ['0', '51', '0', '49']
    """
    lo2, hi2, lo3, hi3 = slice_reach(g, rho1)
    width = max(hi2 - lo2, hi3 - lo3)
    margin = width / 20
    grain = Fraction(10) ** (floor_log10(width) - 1)
    return (max(Fraction(0), round_outward(lo2 - margin, grain, up=False)),
            round_outward(hi2 + margin, grain, up=True),
            max(Fraction(0), round_outward(lo3 - margin, grain, up=False)),
            round_outward(hi3 + margin, grain, up=True))


def joint_origin(g: Geometry, rho1: Fraction) -> tuple[Fraction, Fraction]:
    """The exact origin ``(rho2, rho3)`` of the offsets of a slice far from 0: the lower corner
    of :func:`default_box` (short decimals, a function of the slice alone)."""
    lo2, _, lo3, _ = default_box(g, Fraction(rho1))
    return lo2, lo3

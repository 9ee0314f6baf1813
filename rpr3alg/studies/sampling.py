"""What the studies draw and how they share it out: seeded random geometries and slices
(decimals with two digits), and the contiguous share of a batch job."""
from __future__ import annotations

import random
from fractions import Fraction

from ..core.errors import ConfigError
from ..core.geometry import Geometry

#: Ranges of the random geometries (decimals with two digits) and slices; those of the
#: property tests of the pipeline, so that both explore the same space.
GEOMETRY_RANGES = {"A2x": (0.5, 20), "A3x": (-10, 20), "A3y": (0.5, 20),
                   "d1": (0.5, 25), "d2": (0.5, 25), "d3": (0.5, 25)}
RHO1_RANGE = (0.2, 40)


def random_decimal(rng: random.Random, lo: float, hi: float) -> str:
    """A uniform draw in ``[lo, hi]`` as decimal text with two digits."""
    return f"{rng.uniform(lo, hi):.2f}"


def random_geometry(rng: random.Random, name: str) -> Geometry:
    """A random geometry whose six parameters are decimals with two digits (closing triangles,
    base not collinear: draws that fail the geometry's checks are drawn again)."""
    while True:
        vals = {k: random_decimal(rng, lo, hi) for k, (lo, hi) in GEOMETRY_RANGES.items()}
        try:
            return Geometry.from_text(name, vals)
        except ConfigError:
            continue


def random_rho1(rng: random.Random) -> Fraction:
    return Fraction(random_decimal(rng, *RHO1_RANGE))


def random_case(seed: int) -> tuple[Geometry, Fraction]:
    """One geometry and one slice from ``seed`` (the pipeline's property tests use these)."""
    rng = random.Random(seed)
    g = random_geometry(rng, f"random{seed}")
    return g, random_rho1(rng)


def batch_pairs(cases: list, batch: int, batches: int) -> list:
    """The contiguous share of ``cases`` of batch ``batch`` (0-based) of ``batches``."""
    n = len(cases)
    return cases[batch * n // batches:(batch + 1) * n // batches]

"""The studies' sampler: draws are two-digit decimals inside their ranges, the geometries are
manipulators that close (checked here on the exact parameters, not by the geometry's own
check), a failing draw is drawn again, the same seed gives the same case in any process, and
the batches share the cases out contiguously and completely."""
import os
import random
import re
import subprocess
import sys
from fractions import Fraction

import pytest

from rpr3alg.core.geometry import PARAMETERS
from rpr3alg.studies.sampling import (GEOMETRY_RANGES, RHO1_RANGE, batch_pairs, random_case,
                                      random_decimal, random_geometry, random_rho1)

TWO_DIGITS = re.compile(r"^-?\d+\.\d\d$")


def _in(x: Fraction, lo: float, hi: float) -> bool:
    return Fraction(str(lo)) <= x <= Fraction(str(hi))


def test_random_decimal_has_two_digits_and_stays_in_range():
    rng = random.Random(1)
    for lo, hi in [(0.5, 20), (-10, 20), (0.2, 40), (0, 0.01)]:
        for _ in range(300):
            s = random_decimal(rng, lo, hi)
            assert TWO_DIGITS.match(s), s
            assert _in(Fraction(s), lo, hi), (s, lo, hi)


def test_random_decimal_reaches_both_signs_of_a_range_across_zero():
    rng = random.Random(2)
    xs = [Fraction(random_decimal(rng, -10, 20)) for _ in range(200)]
    assert min(xs) < 0 < max(xs)


@pytest.mark.parametrize("seed", range(40))
def test_random_geometries_close_and_keep_their_ranges(seed):
    g = random_geometry(random.Random(seed), f"s{seed}")
    assert g.name == f"s{seed}"
    for k in PARAMETERS:
        x = getattr(g, k)
        assert (x * 100).denominator == 1, (k, x)                 # two decimals
        assert _in(x, *GEOMETRY_RANGES[k]), (k, x)
    d = (g.d1, g.d2, g.d3)
    assert all(2 * s <= sum(d) for s in d)                    # the triangle closes
    assert g.d3 ** 2 - g.p ** 2 >= 0                          # a real altitude: h2 >= 0
    assert g.A3y != 0 and g.A2x != 0                          # A1, A2, A3 not collinear


class _Scripted(random.Random):
    """A generator whose ``uniform`` returns the values given, in order."""

    def __init__(self, values):
        super().__init__(0)
        self.values = list(values)

    def uniform(self, lo, hi):
        return self.values.pop(0)


def test_a_draw_that_cannot_close_is_drawn_again():
    bad = [10, 1, 10, 25, 0.5, 0.5]          # d1 = 25 > d2 + d3: the platform cannot close
    good = [15.91, 0, 10, 17.04, 16.54, 20.84]
    rng = _Scripted(bad + good)
    g = random_geometry(rng, "paper")
    assert rng.values == []
    assert g.values() == {k: Fraction(f"{v:.2f}") for k, v in zip(PARAMETERS, good)}


def test_random_rho1_is_a_two_digit_decimal_in_range():
    rng = random.Random(3)
    for _ in range(200):
        x = random_rho1(rng)
        assert isinstance(x, Fraction) and (x * 100).denominator == 1
        assert _in(x, *RHO1_RANGE) and x > 0


def test_random_case_is_reproducible_by_seed():
    cases = [random_case(s) for s in range(8)]
    assert cases == [random_case(s) for s in range(8)]
    assert [g.name for g, _ in cases] == [f"random{s}" for s in range(8)]
    assert len({(g.as_text()["d1"], r) for g, r in cases}) == 8    # seeds differ


def test_random_case_is_the_same_in_another_process():
    """Whatever the hash seed: a new interpreter draws the same case."""
    code = ("from rpr3alg.studies.sampling import random_case; "
            "g, r = random_case(11); print(sorted(g.as_text().items()), r)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**os.environ, "PYTHONHASHSEED": "12345"}).stdout
    g, r = random_case(11)
    assert out.strip() == f"{sorted(g.as_text().items())} {r}"


@pytest.mark.parametrize("n", [0, 1, 7, 12, 13])
@pytest.mark.parametrize("batches", [1, 2, 5, 8, 20])
def test_batches_partition_the_cases_contiguously(n, batches):
    cases = list(range(n))
    parts = [batch_pairs(cases, k, batches) for k in range(batches)]
    # each case once, in order: every share is a contiguous run of the cases
    assert [c for part in parts for c in part] == cases
    sizes = [len(p) for p in parts]
    assert max(sizes) - min(sizes) <= 1                           # shared out evenly

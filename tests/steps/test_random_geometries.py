"""Property tests over seeded random geometries and slices (200 of them).

Each: the pipeline runs without an exception, every reported cusp carries a certificate of a
triple root of the direct kinematics (Pellet's test, multiplicity exactly 3), and the paper and
kernel routes agree on Q and on the cusps. A sample of the cusps is re-checked independently
with mpmath's roots of the direct-kinematics sextic.
"""
from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest

from rpr3alg.core.balls import arb_q, h_ball, working_digits
from rpr3alg.studies.sampling import random_case
from rpr3alg.steps.direct_kinematics import sextic_at
from rpr3alg.core.geometry import Geometry
from rpr3alg.steps.pipeline import analyse_slice

N_CASES = 200
DIGITS = 30


def _mpmath_triple(g: Geometry, rho1: Fraction, c) -> bool:
    mpmath.mp.dps = 40
    with working_digits(DIGITS + 20):
        r1 = arb_q(rho1)
        f = sextic_at(g, h_ball(g.h2), r1 * r1, c.rho2 * c.rho2, c.rho3 * c.rho3)
        coeffs = [mpmath.mpf(x.real.mid().str(45, radius=False)) for x in f.coeffs()]
    roots = mpmath.polyroots(list(reversed(coeffs)), maxsteps=300, extraprec=300)
    a = mpmath.mpf(c.a.mid().str(45, radius=False)) if c.a.rad() < 1 else None
    return a is not None and sum(1 for z in roots if abs(z - a) < mpmath.mpf(10) ** -6) == 3


# one batch by default, the other nine with -m slow (about 15 CPU minutes)
@pytest.mark.parametrize("batch", [b if b < 1 else pytest.param(b, marks=pytest.mark.slow)
                                   for b in range(10)])
def test_random_geometries(batch):
    for seed in range(batch * N_CASES // 10, (batch + 1) * N_CASES // 10):
        g, rho1 = random_case(seed)
        paper = analyse_slice(g, rho1, "paper", DIGITS)
        kernel = analyse_slice(g, rho1, "kernel", DIGITS)
        assert paper.Q == kernel.Q, seed
        assert all(c.multiplicity == 3 for c in paper.cusps)
        key = [round(float(c.theta1_deg.mid()), 8) for c in paper.cusps]
        assert key == [round(float(c.theta1_deg.mid()), 8) for c in kernel.cusps], seed
        if seed % 10 == 0:
            for c in paper.cusps:
                if abs(float(c.a.mid())) < 1e3:
                    assert _mpmath_triple(g, rho1, c), (seed, float(c.theta1_deg.mid()))

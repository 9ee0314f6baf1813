"""The whole algorithm for one slice in memory, without Snakemake or files.

>>> from rpr3alg.core.geometry import Geometry
>>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
...                                  "d1": "17.04", "d2": "16.54", "d3": "20.84"})
>>> res = analyse_slice(g, Fraction("14.98"), route="kernel", digits=40)
>>> len(res.cusps)
6
>>> res.completeness().proved        # no cusp outside Q: proved, not conjectured
True
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import flint

from ..core.balls import arb_q, h_ball, working_digits
from ..core.checks import (DEFAULT_DIGITS, digits_setting, geometry_argument, leg_length,
                           route_setting)
from ..core.geometry import Geometry
from .backsub import Backsub, ExactSlice, backsubstitute, check_irreducible_curve, test_pair
from .completeness import Completeness, prove_slice
from .derive import derived
from .direct_kinematics import CuspCheck, triple_solution_check
from .factor import Factor, factorisation, find_Q
from .resultant import ROUTES, resultant
from .roots import RealRoot, real_roots_of_Q


@dataclass
class SliceResult:
    resultant: flint.fmpq_mpoly
    factors: list[Factor]
    Q: flint.fmpq_mpoly
    roots: list[RealRoot]
    backsub: Backsub
    checks: list[CuspCheck]
    geometry: Geometry
    rho1: Fraction
    digits: int
    degenerate: str = ""        # a degenerate design: what was reduced (never silently)

    @property
    def cusps(self) -> list[CuspCheck]:
        return sorted((c for c in self.checks if c.is_cusp),
                      key=lambda c: float(c.theta1_deg.mid()))

    def completeness(self) -> Completeness:
        """The proof that no cusp of the slice lies outside ``Q`` (or what it could not decide),
        :func:`rpr3alg.steps.completeness.prove_slice`."""
        d = derived(self.geometry)
        return prove_slice(self.geometry, self.rho1, d.J, d.K, d.K2, d.DK, self.Q,
                           [r.t for r in self.roots], self.digits)


def analyse_slice(g: Geometry, rho1: Fraction | str | int, route: str = "paper",
                  digits: int = DEFAULT_DIGITS, method: str | None = None) -> SliceResult:
    """Steps 1-7 for the slice ``rho1`` of geometry ``g`` by the ``route`` (``paper`` or
    ``kernel``; ``method`` is its older name, still accepted).

    ``rho1`` is exact: decimal text (``"14.98"``), an int, a Decimal or a Fraction; a binary
    float is refused, as in the config. Arguments are checked with the config's messages.
    """
    g = geometry_argument(g)
    rho1 = leg_length(rho1, "rho1")
    route = route_setting(route, method=method)
    digits = digits_setting(digits)
    d = derived(g)
    # a degenerate design: Q from the kernel pair (the paper's E1 gives it squared there)
    f, e = (getattr(d, n) for n in ROUTES["kernel" if d.degenerate else route])
    R = resultant(f, e, rho1)
    f, e = (getattr(d, n) for n in test_pair(route, g.is_flat)[:2])
    _, factors = factorisation(R)
    Q = factors[find_Q(factors, bool(d.degenerate))].poly
    check_irreducible_curve(d.F1, g.h2, rho1)
    roots = real_roots_of_Q(Q, g.h2, digits)
    with working_digits(digits):
        bs = backsubstitute(f, e, [r.t for r in roots], h_ball(g.h2), arb_q(rho1), digits,
                            ExactSlice(Q, g.h2, rho1))
        checks = [triple_solution_check(g, rho1, c.a.real, roots[c.root].t, digits, d.DK,
                                        c.chart) for c in bs.couples]
    return SliceResult(R, factors, Q, roots, bs, checks, g, rho1, digits, d.degenerate)

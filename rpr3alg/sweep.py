"""Certified sweeps over ``rho1``: ``Q`` computed once per geometry with ``rho1`` symbolic.

The kernel route eliminates ``a`` from ``J`` and ``K`` with ``t``, ``h`` and ``r = rho1`` kept
symbolic (by evaluation at integer ``rho1`` and interpolation); its degree-24 factor
``Q(t, h, rho1)`` then serves every slice. A slice costs a few milliseconds:

1. ``Q(t, h, rho1)`` as a ball polynomial in ``t`` (a table of coefficient polynomials in
   ``rho1``, evaluated), its roots isolated by ``acb_poly.roots`` (each output ball provably
   holds exactly one root), the real ones recognised by the conjugate test;
2. for each real root, the common root of ``J`` and ``K`` in ``a`` (the argument of
   :mod:`rpr3alg.backsub`: ``Q`` divides the resultant, so at a root ``t_i`` with the leading
   coefficient of ``J`` nonzero one root of ``J`` is a root of ``K``; all others are excluded);
3. Pellet's test of :mod:`rpr3alg.cusps` on every couple.

Where a slice is too close to a critical ``rho1`` for the balls to decide (roots of ``Q``
clustering), it falls back to the exact pipeline of :func:`rpr3alg.pipeline.analyse_slice`.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import flint

from .backsub import backsubstitute
from .balls import BivariateBalls, arb_q, h_ball, is_real_root, working_digits
from .cusps import CuspCheck, triple_solution_check
from .errors import CertificationError, DegenerateError
from .factor import factorisation
from .geometry import Geometry
from .polys import degree
from .resultant import resultant_interpolated


@lru_cache(maxsize=16)
def symbolic_Q(g: Geometry) -> flint.fmpq_mpoly:
    """``Q(t, h, rho1)``: the factor of ``Res_a(J, K)`` of degree 24 in ``t`` that involves
    ``rho1``, with ``h`` and ``rho1`` symbolic."""
    from .pipeline import derived
    d = derived(g)
    R = resultant_interpolated(d.J, d.K, param="r")
    _, factors = factorisation(R)
    cands = [f for f in factors if f.degree_t == 24 and degree(f.poly, "r") > 0]
    if len(cands) != 1 or cands[0].multiplicity != 1:
        raise DegenerateError(f"geometry {g.name}: the kernel resultant with rho1 symbolic has no "
                              "single simple factor of degree 24 in tan(theta1/2)")
    return cands[0].poly


@dataclass
class SweepSlice:
    rho1: Fraction
    cusps: list[CuspCheck]
    route: str  # "symbolic Q" or "exact pipeline" (fallback)


class Sweeper:
    """Per-geometry precomputation for fast certified slices."""

    def __init__(self, g: Geometry, digits: int = 30):
        from .pipeline import derived
        self.g = g
        self.digits = digits
        self.d = derived(g)
        self.Q = symbolic_Q(g)
        with working_digits(digits):
            self.h = h_ball(g.h2)
            self.Q_table = BivariateBalls(self.Q, "t", "r", {"h": self.h})

    def slice(self, rho1: Fraction) -> SweepSlice:
        with working_digits(self.digits):
            try:
                return SweepSlice(rho1, self._fast(rho1), "symbolic Q")
            except (ValueError, CertificationError):
                pass
        from .pipeline import analyse_slice
        return SweepSlice(rho1, analyse_slice(self.g, rho1, "kernel", self.digits).cusps,
                          "exact pipeline")

    def _fast(self, rho1: Fraction) -> list[CuspCheck]:
        r = arb_q(rho1)
        q = self.Q_table.at(r)
        if q.coeffs()[-1].contains(0):
            raise CertificationError("leading coefficient of Q not decided")
        zs = q.roots(tol=flint.arb(10) ** (-self.digits), maxprec=4 * flint.ctx.prec)
        ts = [z.real for z in zs if is_real_root(z, zs)]
        bs = backsubstitute(self.d.J, self.d.K, ts, self.h, r, self.digits)
        checks = [triple_solution_check(self.g, rho1, c.a.real, ts[c.root], self.digits,
                                        self.d.DK, c.chart) for c in bs.couples]
        return sorted((c for c in checks if c.is_cusp), key=lambda c: float(c.theta1_deg.mid()))


_WORKER: Sweeper | None = None


def _init_worker(g: Geometry, digits: int) -> None:
    global _WORKER
    _WORKER = Sweeper(g, digits)


def _count(rho1: Fraction) -> tuple[Fraction, int, str]:
    s = _WORKER.slice(rho1)
    return rho1, len(s.cusps), s.route


def sweep_counts(g: Geometry, rho1s: list[Fraction], digits: int = 30,
                 workers: int = 1) -> list[tuple[Fraction, int, str]]:
    """Certified number of cusps of every slice, in the order given; ``workers`` processes."""
    if workers <= 1:
        _init_worker(g, digits)
        return [_count(r) for r in rho1s]
    import multiprocessing as mp
    symbolic_Q(g)  # computed once, inherited by the forked workers
    ctx = mp.get_context("fork")
    with ctx.Pool(workers, initializer=_init_worker, initargs=(g, digits)) as pool:
        return pool.map(_count, rho1s, chunksize=max(1, len(rho1s) // (4 * workers)))

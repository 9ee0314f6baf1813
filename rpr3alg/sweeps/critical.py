"""Stage ``critical``: the values of ``rho1`` where the number of cusps changes.

The real roots of ``Q(t, h, rho1)`` (``h`` the platform's altitude) can only appear or vanish
where two of them meet, a root of the discriminant ``D(rho1) = Disc_t Q(t, h, rho1)``, or where
one passes through infinity, a root of the leading coefficient in ``t``. ``D`` is computed
exactly: ``Q`` has coefficients in ``Q(h)`` with ``h^2 = h2`` rational, so ``D = A + h B`` with
``A, B`` integer polynomials; ``Q`` is symmetric under ``t -> -1/t, rho1 -> -rho1``, a
substitution that keeps the discriminant, so they are polynomials in ``rho1^2``. Modulo a prime
``p`` in which ``h2`` is a square ``s^2``, ``D`` at ``h = s`` and ``h = -s`` is evaluated at
roots of unity (univariate resultants ``Res_t(Q, dQ/dt)`` divided by the leading coefficient)
and interpolated by an inverse Fourier transform
(:func:`rpr3alg.algebra.discriminant.discriminant_in_square`); the Chinese remainder theorem
over enough primes (a Hadamard bound) gives ``A`` and ``B`` exactly. The real roots of the norm
``A^2 - h2 B^2`` in ``rho1^2`` (the candidates, by their square roots) and of the norm of the
leading coefficient are isolated with certified balls;
those where ``A + h B`` at the real ``h`` provably does not vanish (roots of the conjugate
``A - h B`` only) are left out.

Between two consecutive candidates the number of real roots of ``Q`` is constant, so the cusp
count is taken once per gap, by a certified slice at an exact rational point of the gap; a
critical value is a candidate where the counts of the two neighbouring gaps differ. Its enclosure
is the candidate's ball (far narrower than ``1e-12``).

The triple-solution filter (one common root of ``J`` and ``K`` per root of ``Q``, real, a triple
direct-kinematic root) can only change its verdict where a root of ``Q`` becomes a root of
another factor of the resultant or the resultant vanishes identically (see
:func:`filter_candidates`); those values are candidates too.

The CRT stops at a proven bound (:func:`rpr3alg.algebra.discriminant.discriminant_parts`): the
candidate polynomials are exact. A quadruple direct-kinematic root inside a gap would need ``J``
and ``K`` tangent there, a multiple root of ``Res_a(J, K)`` over a root of ``Q``: a root of the
discriminant or of ``Res_t(Q, G)``, both candidates. That the counts are the cusps (no cusp
outside ``Q``) is proved by the ``completeness`` stage (:mod:`rpr3alg.sweeps.completeness`),
whose verdict the sidecar repeats. The stage gives up with a clear error past
:data:`rpr3alg.algebra.discriminant.MAX_PRIMES` primes.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import flint
import pandas as pd

from ..algebra.discriminant import discriminant_in_square, discriminant_parts
from ..algebra.norms import int_poly, leading_coefficient, norm_real_roots, split_in_root
from ..core.artifacts import read_poly, read_polys, write_sidecar, write_table
from ..core.balls import exact_point
from ..core.checks import SWEEP_DIGITS, digits_setting, geometry_argument, rho1_interval
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import SLICE, degree
from ..core.scale import round_outward
from .completeness import read_range_verdict
from .sweep import Sweeper, symbolic_factors


def merge_candidates(cands: list[tuple[flint.arb, str]]) -> list[tuple[flint.arb, str]]:
    """Overlapping candidate balls as one candidate (their union; kinds joined), in order: a
    value that is a root of two candidate polynomials is one candidate, with no empty gap
    between its copies."""
    out: list[tuple[flint.arb, str]] = []
    for r, kind in sorted(cands, key=lambda c: (_lower(c[0]), _upper(c[0]))):
        if out and _lower(r) <= _upper(out[-1][0]):
            prev, kinds = out[-1]
            names = sorted(set(kinds.split(" + ")) | {kind})
            out[-1] = (prev.union(r), " + ".join(names))
        else:
            out.append((r, kind))
    return out


@dataclass
class Critical:
    lo: Fraction          # exact enclosure [lo, hi] of the critical value
    hi: Fraction
    before: int | None    # None: the neighbouring gap's sample is undecided
    after: int | None
    kind: str


def _lower(x: flint.arb) -> Fraction:
    return exact_point(x.lower())


def _upper(x: flint.arb) -> Fraction:
    return exact_point(x.upper())


def _roots_in_rho1(P: flint.fmpq_mpoly, h2: Fraction, lo: Fraction, hi: Fraction
                   ) -> list[flint.arb]:
    """Certified real roots in ``[lo, hi]`` of ``P(h, rho1)`` at ``h = +sqrt(h2)`` (those of
    its norm, less those provably of the conjugate only)."""
    e, o = (int_poly({k[0]: c for k, c in part.items()}) for part in split_in_root(P, h2, ("r",)))
    return norm_real_roots(e, o, h2, lo, hi, conjugate=False)


def discriminant_candidates(Q: flint.fmpq_mpoly, h2: Fraction, lo: Fraction, hi: Fraction
                            ) -> tuple[list[tuple[flint.arb, str]], int]:
    """The certified real roots in ``[lo, hi]`` of the discriminant of ``Q`` in ``t`` at the
    real ``h`` (a root of the norm kept unless it is provably the conjugate's only), and the
    number of primes its exact computation took.

    ``Q`` is symmetric under ``t -> -1/t, rho1 -> -rho1``, so its discriminant is a polynomial
    in ``rho1^2`` (:func:`rpr3alg.algebra.discriminant.discriminant_in_square`): its roots are
    taken in ``y = rho1^2`` on ``[lo^2, hi^2]`` (half the degree), then ``rho1 = sqrt(y)``.
    Without the symmetry, the resultant ``Res_t(Q, dQ/dt)`` in ``rho1`` (the discriminant times
    the leading coefficient, whose roots are candidates anyway)."""
    parts = discriminant_in_square(Q, h2)
    if parts is None:
        A, B, primes = discriminant_parts(Q, h2)
        return [(r, "discriminant of Q")
                for r in norm_real_roots(A, B, h2, lo, hi, conjugate=False)], primes
    A, B, primes = parts
    out = []
    for y in norm_real_roots(A, B, h2, lo * lo, hi * hi, conjugate=False):
        # a ball not provably outside [lo^2, hi^2] may reach below 0: its root is >= 0 there
        x = y.sqrt() if y > 0 else flint.arb(0).union(y.upper().sqrt())
        out.append((x, "discriminant of Q"))
    return out, primes


def filter_candidates(Q: flint.fmpq_mpoly, cofactors, h2: Fraction, lo: Fraction, hi: Fraction
                      ) -> list[tuple[flint.arb, str]]:
    """The values of ``rho1`` where the triple-solution filter may change its verdict on a
    root of ``Q`` although ``Q``'s real roots stay simple.

    At a root ``t_i`` of ``Q`` with ``Res_a(J, K)`` vanishing to order 1 (a simple root of ``Q``
    that is a root of no other factor), the curves ``J = 0`` and ``K = 0`` meet exactly once over
    ``t_i``, transversally (the order of the resultant is the sum of the intersection
    multiplicities over ``t_i``): the common root is unique, hence real, and the couple stands.
    So a verdict can only change where ``Q`` meets another factor ``G`` of the resultant, a root
    of ``Res_t(Q, G)``, or where a factor free of ``t`` vanishes (the resultant then vanishes
    identically in ``t``)."""
    out = []
    for G in cofactors:
        if degree(G, "t") > 0:
            P, kind = Q.resultant(G, "t"), "Q meets another factor of the resultant"
        else:
            P, kind = G, "the resultant vanishes identically in t"
        if degree(P, "r") <= 0:
            continue   # constant in rho1 (a constant factor too): no critical value
        out += [(r, kind) for r in _roots_in_rho1(P, h2, lo, hi)]
    return out


def critical_values(g: Geometry, lo: Fraction, hi: Fraction, digits: int = SWEEP_DIGITS, Q=None,
                    cofactors=None):
    """Every ``rho1`` in ``[lo, hi]`` where the number of cusps changes, and the gaps between
    candidates: ``(sample, certified count at the sample, gap_lo, gap_hi)``, or None for a gap
    of no width (the count None where no route decides the sample,
    :meth:`rpr3alg.sweeps.sweep.Sweeper.slice`)."""
    g = geometry_argument(g)
    lo, hi = rho1_interval(lo, hi, keys=("from", "to", ""))
    digits = digits_setting(digits, "digits")
    sw = Sweeper(g, digits, Q)
    old = flint.ctx.prec
    flint.ctx.prec = 256
    try:
        cands, primes = discriminant_candidates(sw.Q, g.h2, lo, hi)
        cands += [(r, "leading coefficient of Q")
                  for r in _roots_in_rho1(leading_coefficient(sw.Q, "t"), g.h2, lo, hi)]
        if cofactors is None:
            cofactors = symbolic_factors(g)[1]
        cands += filter_candidates(sw.Q, cofactors, g.h2, lo, hi)
        cands = merge_candidates(cands)
        bounds = [lo] + [x for r, _ in cands for x in (_lower(r), _upper(r))] + [hi]
    finally:
        flint.ctx.prec = old
    gaps = []
    for k in range(len(cands) + 1):
        a, b = bounds[2 * k], bounds[2 * k + 1]
        if b <= a:
            gaps.append(None)
            continue
        mid = Fraction((a + b) / 2).limit_denominator(10**15)
        if not a < mid < b:
            mid = (a + b) / 2
        s = sw.slice(mid)
        gaps.append((mid, s.count, a, b))
    out = []
    for k, (_, kind) in enumerate(cands):
        left, right = gaps[k], gaps[k + 1]
        if left and right and left[1] != right[1]:
            # a gap whose sample no route decides: the candidate may be critical, kept as such
            note = "" if None not in (left[1], right[1]) else \
                " (the count of a neighbouring gap is undecided)"
            out.append(Critical(bounds[2 * k + 1], bounds[2 * k + 2], left[1], right[1],
                                kind + note))
    return out, gaps, cands, primes


DECIMAL_30 = Fraction(1, 10**30)   # the grain of the enclosures written to the table


def run(Q: str, cofactors: str, completeness: str, geometry: Geometry,
        rho1_range: tuple[Fraction, ...], digits: int, table: str, sidecar: str) -> dict:
    """The stage: every critical value of ``rho1`` in ``rho1_range`` (``from:to``), and whether
    the counts are complete by proof (the ``completeness`` stage's verdict over the range)."""
    g, Q_path, cofactors_path, out = geometry, Q, cofactors, table
    lo, hi = rho1_range
    crit, gaps, cands, primes = critical_values(g, lo, hi, digits, read_poly(Q_path, SLICE),
                                                read_polys(cofactors_path, SLICE))
    rows = []
    for c in crit:
        lo_t = round_outward(c.lo, DECIMAL_30, up=False)    # outward, 30 decimals
        hi_t = round_outward(c.hi, DECIMAL_30, up=True)
        rows.append({"rho1_lo": canonical_decimal(lo_t), "rho1_hi": canonical_decimal(hi_t),
                     "cusps_before": c.before, "cusps_after": c.after,
                     "width": f"{float(hi_t - lo_t):.1e}", "kind": c.kind})
    write_table(out, pd.DataFrame(rows, columns=["rho1_lo", "rho1_hi", "cusps_before",
                                                 "cusps_after", "width", "kind"]))
    write_sidecar(sidecar, "critical",
                  {"geometry": g.as_text(), "from": str(lo), "to": str(hi), "digits": digits},
                  inputs=[Q_path, cofactors_path, completeness], outputs=[out],
                  summary={"critical_values": len(rows), "candidates": len(cands),
                           "complete": read_range_verdict(completeness),
                           "primes": primes,
                           "crt_stopping": "product of the primes above twice a Hadamard bound",
                           "candidate_kinds": sorted({k for _, k in cands})})
    return {"critical_values": len(rows), "candidates": len(cands)}


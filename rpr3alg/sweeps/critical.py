"""Stage ``critical``: the values of ``rho1`` where the number of cusps changes.

The real roots of ``Q(t, h, rho1)`` (``h`` the platform's altitude) can only appear or vanish
where two of them meet, a root of the discriminant ``D(rho1) = Disc_t Q(t, h, rho1)``, or where
one passes through infinity, a root of the leading coefficient in ``t``. ``D`` is computed
exactly: ``Q`` has coefficients in ``Q(h)`` with ``h^2 = h2`` rational, so ``D = A + h B`` with
``A, B`` integer polynomials in ``rho1`` (taken from ``Res_t(Q, dQ/dt)``, the discriminant times
the leading coefficient). Modulo a prime ``p`` in which ``h2`` is a square ``s^2``,
python-flint's ``nmod_mpoly.resultant`` at ``h = s`` and ``h = -s`` gives ``A`` and ``B``
modulo ``p``; the Chinese remainder theorem over enough primes (a Hadamard bound) gives them
exactly. The real
roots of the norm ``A^2 - h2 B^2`` (the candidates; they include the roots of the conjugate
``A - h B``) and of the norm of the leading coefficient are isolated with certified balls.

Between two consecutive candidates the number of real roots of ``Q`` is constant, so the cusp
count is taken once per gap, by a certified slice at an exact rational point of the gap; a
critical value is a candidate where the counts of the two neighbouring gaps differ. Its enclosure
is the candidate's ball (far narrower than ``1e-12``).

The triple-solution filter (one common root of ``J`` and ``K`` per root of ``Q``, real, a triple
direct-kinematic root) can only change its verdict where a root of ``Q`` becomes a root of
another factor of the resultant or the resultant vanishes identically (see
:func:`filter_candidates`); those values are candidates too.

The CRT stops at a proven bound (:func:`discriminant_parts`): the candidate polynomials are
exact. What is not computed: a quadruple direct-kinematic root inside a gap is excluded by a
genericity argument (two cusps merging, a double root of ``Q``). The stage gives up with a clear
error past ``MAX_PRIMES`` primes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint

from ..core.balls import arb_q
from ..core.errors import CertificationError
from ..core.geometry import Geometry


#: A cap on the primes of the multi-modular discriminant (about 124k bits; 233 suffice for the
#: paper's manipulator).
MAX_PRIMES = 2000


def _split_in_h(p: flint.fmpq_mpoly, h2: Fraction, keep: tuple[str, ...]):
    """``p = e + h o`` modulo ``h^2 = h2``, as integer dicts over the exponents of ``keep``,
    scaled by a common integer so that all coefficients are integers."""
    ctx = p.context()
    ih = ctx.variable_to_index("h")
    idx = [ctx.variable_to_index(v) for v in keep]
    e, o = {}, {}
    for exps, c in p.terms():
        k = int(exps[ih])
        v = Fraction(int(c.p), int(c.q)) * h2 ** (k // 2)
        tgt = e if k % 2 == 0 else o
        key = tuple(int(exps[i]) for i in idx)
        tgt[key] = tgt.get(key, 0) + v
    den = math.lcm(*(v.denominator for v in list(e.values()) + list(o.values())), 1)
    return ({k: int(v * den) for k, v in e.items()}, {k: int(v * den) for k, v in o.items()})


def _primes_with_root(h2: Fraction, start: int = 1 << 62):
    """Primes ``p = 3 mod 4`` below ``start`` in which ``h2`` is a nonzero square, with
    ``s = sqrt(h2) mod p``."""
    p = start
    while True:
        p = _prev_prime(p)
        if p % 4 != 3 or h2.denominator % p == 0:
            continue
        if h2 == 0:
            yield p, 0
            continue
        if h2.numerator % p == 0:
            continue
        x = h2.numerator % p * pow(h2.denominator % p, -1, p) % p
        if pow(x, (p - 1) // 2, p) == 1:
            yield p, pow(x, (p + 1) // 4, p)


def _prev_prime(n: int) -> int:
    n -= 1
    while not flint.fmpz(n).is_prime():
        n -= 1
    return n


def _crt_into(acc: dict, mod_vals: dict, M: int, p: int) -> None:
    """Update the symmetric CRT residues ``acc`` (modulo ``M``) with values modulo ``p``."""
    inv = pow(M % p, -1, p)
    newM = M * p
    for k in set(acc) | set(mod_vals):
        old = acc.get(k, 0)
        x = old + M * (((mod_vals.get(k, 0) - old) * inv) % p)
        if x > newM // 2:
            x -= newM
        acc[k] = x


def _int_poly(d: dict) -> flint.fmpz_poly:
    """An integer polynomial in ``rho1`` from ``{degree: coefficient}``."""
    return flint.fmpz_poly([d.get(k, 0) for k in range(max(d, default=-1) + 1)])


def resultant_bound(e: dict, o: dict) -> int:
    """A bound on the coefficients of ``R(h, rho1) = Res_t(P, dP/dt)``, ``P = e + h o``.

    Hadamard's inequality on the Sylvester matrix at any point of the unit torus
    ``|h| = |rho1| = 1``, where an entry ``c_k(h, rho1)`` is at most its l1 norm, bounds
    ``|R|`` there; by Cauchy's estimate every coefficient of ``R`` is at most that maximum."""
    n = max(k[0] for k in list(e) + list(o))
    l1 = [0] * (n + 1)
    for part in (e, o):
        for (kt, _), c in part.items():
            l1[kt] += abs(c)
    rows_p = sum(x * x for x in l1)                            # n - 1 rows of P
    rows_dp = sum((k * x) ** 2 for k, x in enumerate(l1))       # n rows of P'
    return math.isqrt(rows_p ** (n - 1) * rows_dp ** n) + 1


def discriminant_parts(Q: flint.fmpq_mpoly, h2: Fraction
                       ) -> tuple[flint.fmpz_poly, flint.fmpz_poly, int]:
    """``A, B`` in ``Z[rho1]`` with ``Res_t(Q, dQ/dt) = c (A(rho1) + h B(rho1))`` modulo
    ``h^2 = h2`` (``c`` a positive rational; the resultant is the discriminant times the leading
    coefficient, so its roots are those of both), by multi-modular resultants; also the number
    of primes used.

    Exact, not probabilistic: with ``den Q = P = e + h o`` (``e, o`` integer), ``R = Res_t(P,
    P')`` has degree at most ``K' = 2 deg_t Q - 1`` in ``h``; ``A = d^K sum R_2k h2^k`` and
    ``B = d^K sum R_2k+1 h2^k`` (``h2 = n / d``, ``K = K' // 2``) are integer polynomials whose
    coefficients are at most ``H sum_k n^k d^(K - k)``, ``H`` of :func:`resultant_bound`. The
    CRT runs until the product of the primes exceeds twice that bound."""
    e, o = _split_in_h(Q, h2, ("t", "r"))
    n_t = max(k[0] for k in list(e) + list(o))
    K = (2 * n_t - 1) // 2
    num, den = h2.numerator, h2.denominator
    bound = resultant_bound(e, o) * sum(num ** k * den ** (K - k) for k in range(K + 1))
    A: dict = {}
    B: dict = {}
    M, used = 1, 0
    for p, s in _primes_with_root(h2):
        if M > 2 * bound:
            break
        if used >= MAX_PRIMES:
            raise CertificationError(
                f"the resultant of Q and dQ/dt needs more than {MAX_PRIMES} primes of 62 bits")
        ctx = flint.nmod_mpoly_ctx.get(("t", "r"), modulus=p, ordering="lex")
        res = []
        for sg in (s, p - s):
            terms = {k: c % p for k, c in e.items()}
            for k, c in o.items():
                terms[k] = (terms.get(k, 0) + c * sg) % p
            P = ctx.from_dict({k: c for k, c in terms.items() if c})
            res.append(P.resultant(P.derivative("t"), "t") if P.degrees()[0] == n_t else None)
        if res[0] is None or res[1] is None:
            continue   # the leading coefficient vanishes mod p: an unlucky prime
        scale = pow(den, K, p)
        inv2 = pow(2, -1, p)
        a = {int(ex[1]): int(c) * inv2 * scale % p for ex, c in (res[0] + res[1]).terms()}
        if s:
            inv2s = pow(2 * s, -1, p)
            b = {int(ex[1]): int(c) * inv2s * scale % p for ex, c in (res[0] - res[1]).terms()}
        else:
            b = {}
        _crt_into(A, a, M, p)
        _crt_into(B, b, M, p)
        M *= p
        used += 1
    return _int_poly(A), _int_poly(B), used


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


def _norm_real_roots(A: flint.fmpz_poly, B: flint.fmpz_poly, h2: Fraction, lo: Fraction,
                     hi: Fraction) -> list[flint.arb]:
    """Certified real roots in ``[lo, hi]`` of ``A^2 - h2 B^2`` (all candidates)."""
    N = A * A * h2.denominator - B * B * h2.numerator
    out = []
    if N.degree() <= 0:
        return out
    _, factors = N.factor_squarefree()
    for f, _m in factors:
        if f.degree() < 1:
            continue
        for z, _ in f.complex_roots():
            # keep every real root not provably outside [lo, hi] (a superset is harmless)
            if z.imag.is_zero() and not (z.real < arb_q(lo) or z.real > arb_q(hi)):
                out.append(z.real)
    out.sort(key=lambda r: float(r.mid()))
    return out


def _leading_coefficient(Q: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    ctx = Q.context()
    it = ctx.variable_to_index("t")
    n = max(int(e[it]) for e, _ in Q.terms())
    return ctx.from_dict({e: c for e, c in Q.terms() if int(e[it]) == n})


@dataclass
class Critical:
    lo: Fraction          # exact enclosure [lo, hi] of the critical value
    hi: Fraction
    before: int
    after: int
    kind: str


def _lower(x: flint.arb) -> Fraction:
    m, e = x.lower().man_exp()
    return Fraction(int(m)) * Fraction(2) ** int(e)


def _upper(x: flint.arb) -> Fraction:
    m, e = x.upper().man_exp()
    return Fraction(int(m)) * Fraction(2) ** int(e)


def _roots_in_rho1(P: flint.fmpq_mpoly, h2: Fraction, lo: Fraction, hi: Fraction
                   ) -> list[flint.arb]:
    """Certified real roots in ``[lo, hi]`` of ``P(h, rho1)`` at ``h = +-sqrt(h2)`` (those of
    its norm, a superset)."""
    e, o = (_int_poly({k[0]: c for k, c in part.items()}) for part in _split_in_h(P, h2, ("r",)))
    return _norm_real_roots(e, o, h2, lo, hi)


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
    from ..core.polys import degree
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


def critical_values(g: Geometry, lo: Fraction, hi: Fraction, digits: int = 30, Q=None,
                    cofactors=None):
    """Every ``rho1`` in ``[lo, hi]`` where the number of cusps changes, and the gaps between
    candidates: ``(sample, certified count at the sample, gap_lo, gap_hi)``, or None for a gap
    of no width."""
    from ..core.checks import digits_setting, geometry_argument, leg_length
    from ..core.errors import ConfigError
    from .sweep import Sweeper
    g = geometry_argument(g)
    lo, hi = leg_length(lo, "from"), leg_length(hi, "to")
    if lo >= hi:
        raise ConfigError("from", lo, f"must be below to ({hi})")
    digits = digits_setting(digits, "digits")
    sw = Sweeper(g, digits, Q)
    old = flint.ctx.prec
    flint.ctx.prec = 256
    try:
        A, B, primes = discriminant_parts(sw.Q, g.h2)
        cands = [(r, "discriminant of Q") for r in _norm_real_roots(A, B, g.h2, lo, hi)]
        cands += [(r, "leading coefficient of Q")
                  for r in _roots_in_rho1(_leading_coefficient(sw.Q), g.h2, lo, hi)]
        if cofactors is None:
            from .sweep import symbolic_factors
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
        gaps.append((mid, len(s.cusps), a, b))
    out = []
    for k, (_, kind) in enumerate(cands):
        left, right = gaps[k], gaps[k + 1]
        if left and right and left[1] != right[1]:
            out.append(Critical(bounds[2 * k + 1], bounds[2 * k + 2], left[1], right[1], kind))
    return out, gaps, cands, primes


def run(g: Geometry, Q_path: str, cofactors_path: str, lo: Fraction, hi: Fraction, digits: int,
        out: str) -> dict:
    from pathlib import Path

    import pandas as pd

    from ..core.artifacts import read_poly, read_polys, write_sidecar, write_table
    from ..core.polys import SLICE
    crit, gaps, cands, primes = critical_values(g, lo, hi, digits, read_poly(Q_path, SLICE),
                                                read_polys(cofactors_path, SLICE))
    rows = []
    for c in crit:
        lo_t = math.floor(c.lo * 10**30) / Fraction(10**30)    # outward, 30 decimals
        hi_t = math.ceil(c.hi * 10**30) / Fraction(10**30)
        rows.append({"rho1_lo": _dec(lo_t),
                     "rho1_hi": _dec(hi_t), "cusps_before": c.before, "cusps_after": c.after,
                     "width": f"{float(hi_t - lo_t):.1e}", "kind": c.kind})
    write_table(out, pd.DataFrame(rows, columns=["rho1_lo", "rho1_hi", "cusps_before",
                                                 "cusps_after", "width", "kind"]))
    write_sidecar(Path(out).with_suffix(".json"), "critical",
                  {"geometry": g.as_text(), "from": str(lo), "to": str(hi), "digits": digits},
                  inputs=[Q_path, cofactors_path], outputs=[out],
                  summary={"critical_values": len(rows), "candidates": len(cands),
                           "primes": primes,
                           "crt_stopping": "product of the primes above twice a Hadamard bound",
                           "candidate_kinds": sorted({k for _, k in cands})})
    return {"critical_values": len(rows), "candidates": len(cands)}


def _dec(x: Fraction) -> str:
    from ..core.exact import canonical_decimal
    return canonical_decimal(x)

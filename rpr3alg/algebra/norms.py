"""Polynomials over the quadratic field ``Q(h)``, ``h^2 = h2`` (the platform's altitude): the
split into rational parts, the norm of a polynomial in ``h`` (its roots include those of the
polynomial at the real ``h``), and the certified real roots of a norm."""
from __future__ import annotations

import math
from fractions import Fraction

import flint

from ..core.balls import arb_q


# --- polynomials over Q(h), h^2 = h2 --------------------------------------------------------------

def rational_sqrt(x: Fraction) -> Fraction | None:
    """The square root of ``x >= 0`` when it is rational, else None."""
    n, d = x.numerator, x.denominator
    rn, rd = math.isqrt(n), math.isqrt(d)
    return Fraction(rn, rd) if rn * rn == n and rd * rd == d else None


def split_in_root(p: flint.fmpq_mpoly, h2: Fraction, keep: tuple[str, ...], root: str = "h"):
    """``p = e + h o`` modulo ``h^2 = h2`` (``h`` the variable ``root``), as integer dicts over
    the exponents of the variables ``keep``, scaled by a common integer so that all
    coefficients are integers."""
    ctx = p.context()
    ih = ctx.variable_to_index(root)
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


def norm_at_h(p: flint.fmpq_mpoly, h2: Fraction, var: str) -> flint.fmpz_poly | None:
    """``p`` (in ``h`` and ``var`` only) at ``h = sqrt(h2)`` as an integer polynomial in ``var``
    whose real roots include those of ``p``: its norm ``e^2 - h2 o^2`` (the roots of ``p`` at
    ``-h`` too), or ``p`` itself scaled to integers when ``h`` is rational. None when ``p``
    vanishes at the real ``h`` for every value of ``var``.

    >>> h, r = flint.fmpq_mpoly_ctx.get(("h", "r"), "lex").gens()
    >>> norm_at_h(r**2 - h, Fraction(2), "r")        # (r^2 - sqrt 2)(r^2 + sqrt 2)
    x^4 + (-2)
    >>> norm_at_h(r - h, Fraction(9, 4), "r"), norm_at_h(r * h - r, Fraction(1), "r")
    (2*x + (-3), None)
    """
    e, o = split_in_root(p, Fraction(h2), keep=(var,))
    E, O = (int_poly({k[0]: c for k, c in part.items()}) for part in (e, o))
    if E.is_zero() and O.is_zero():
        return None
    h2 = Fraction(h2)
    root = rational_sqrt(h2)
    N = (E * root.denominator + O * root.numerator if root is not None
         else E * E * h2.denominator - O * O * h2.numerator)
    return None if N.is_zero() else N


def int_poly(d: dict) -> flint.fmpz_poly:
    """An integer polynomial from ``{degree: coefficient}``."""
    return flint.fmpz_poly([d.get(k, 0) for k in range(max(d, default=-1) + 1)])


def leading_coefficient(p: flint.fmpq_mpoly, var: str) -> flint.fmpq_mpoly:
    """The terms of ``p`` of the highest degree in ``var`` (the leading coefficient times that
    power of ``var``)."""
    ctx = p.context()
    it = ctx.variable_to_index(var)
    n = max(int(e[it]) for e, _ in p.terms())
    return ctx.from_dict({e: c for e, c in p.terms() if int(e[it]) == n})


def norm_real_roots(A: flint.fmpz_poly, B: flint.fmpz_poly, h2: Fraction, lo: Fraction,
                    hi: Fraction, conjugate: bool = True) -> list[flint.arb]:
    """Certified real roots in ``[lo, hi]`` of the norm ``A^2 - h2 B^2`` of ``A + h B`` (those
    of ``A + h B`` and of its conjugate), sorted; every root not provably outside is kept.
    With ``conjugate`` False, a root where ``A + h B`` at ``h = +sqrt(h2)`` provably does not
    vanish (a root of the conjugate only) is left out: each ball holds one root of the norm,
    and ``A + h B`` evaluated on the ball excludes 0 (at 2, 4, ... times the working precision,
    up to the coefficients' size; kept where still undecided)."""
    N = A * A * h2.denominator - B * B * h2.numerator
    out = []
    if N.degree() <= 0:
        return out
    for f in _root_parts(N):
        for z, _ in f.complex_roots():
            # keep every real root not provably outside [lo, hi] (a superset is harmless)
            if z.imag.is_zero() and not (z.real < arb_q(lo) or z.real > arb_q(hi)):
                out.append(z.real)
    out.sort(key=lambda r: float(r.mid()))
    if conjugate:
        return out
    plus = _PlusValue(A, B, h2)
    return [r for r in out if plus.may_vanish(r)]


def _root_parts(N: flint.fmpz_poly) -> list[flint.fmpz_poly]:
    """Polynomials whose roots together are those of ``N``: ``x`` (for a root 0), the
    primitive ``g = gcd(M, M')`` and ``M / g^2`` when that division is exact (``N = x^k M``),
    else ``M``'s squarefree factors. One gcd instead of the squarefree decomposition's several
    (the discriminant's norm is ``x^k v u^2``: 0.4 s instead of 0.6 s for the paper's)."""
    k = next(i for i, c in enumerate(N.coeffs()) if c != 0)
    parts = [flint.fmpz_poly([0, 1])] if k else []
    M = N.right_shift(k)
    g = M.gcd(M.derivative())
    if g.degree() < 1:
        return parts + [M]
    g = g / g.content()
    q, r = divmod(M, g * g)
    if r == 0:
        return parts + [g, q]
    return parts + [f for f, _ in M.factor_squarefree()[1]]


class _PlusValue:
    """``A + sqrt(h2) B`` on balls, at increasing precisions (their ball polynomials made
    once): the evaluation's cancellation may need more bits than the ball's."""

    def __init__(self, A: flint.fmpz_poly, B: flint.fmpz_poly, h2: Fraction):
        self.A, self.B, self.h2 = A, B, h2
        self.top = max(A.height_bits(), 0 if B.is_zero() else B.height_bits()) + 64
        self.polys: dict[int, tuple] = {}

    def may_vanish(self, r: flint.arb) -> bool:
        """False when ``A(r) + sqrt(h2) B(r)`` provably excludes 0 (precision doubled from the
        working one up to the coefficients' size)."""
        old = prec = flint.ctx.prec
        try:
            while True:
                flint.ctx.prec = prec
                if prec not in self.polys:
                    h = arb_q(self.h2).sqrt() if self.h2 else flint.arb(0)
                    self.polys[prec] = (flint.arb_poly(self.A.coeffs()),
                                        h * flint.arb_poly(self.B.coeffs()))
                a, hb = self.polys[prec]
                if not (a(r) + hb(r)).contains(0):
                    return False
                if prec >= self.top:
                    return True
                prec = min(2 * prec, self.top)
        finally:
            flint.ctx.prec = old

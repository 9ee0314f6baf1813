"""Polynomials over a number field ``K = Q[t]/(m)`` (the field of a root ``theta1`` of ``Q``):
inverses and the gcd that decides exactly where the balls cannot (a root of ``Q`` over which
the cusp condition vanishes at two roots of ``F1``)."""
from __future__ import annotations

import flint


# --- polynomials over a number field K = Q[t]/(m) --------------------------------------------------
# An element of K is a rational polynomial in t reduced modulo the irreducible m; a polynomial of
# K[x] is the list of its coefficients (lowest degree first), without trailing zeros.

def field_inverse(u: flint.fmpq_poly, m: flint.fmpq_poly) -> flint.fmpq_poly:
    """``1/u`` in ``Q[t]/(m)`` (``m`` irreducible, ``u`` not 0 modulo ``m``).

    >>> field_inverse(flint.fmpq_poly([0, 1]), flint.fmpq_poly([-2, 0, 1]))   # 1/t = t/2
    1/2*x
    """
    g, s, _ = u.xgcd(m)
    if g.degree() != 0:
        raise ZeroDivisionError("not invertible modulo m")
    return (s / g.coeffs()[0]) % m


def _trimmed(p: list[flint.fmpq_poly]) -> list[flint.fmpq_poly]:
    while p and p[-1].is_zero():
        p = p[:-1]
    return p


def number_field_gcd(A: list[flint.fmpq_poly], B: list[flint.fmpq_poly],
                     m: flint.fmpq_poly) -> list[flint.fmpq_poly]:
    """The monic gcd of ``A`` and ``B`` in ``K[x]``, ``K = Q[t]/(m)`` for an irreducible ``m``
    (Euclid's algorithm, exact): its degree is the number of common roots, with multiplicity,
    of ``A(., tau)`` and ``B(., tau)`` for every root ``tau`` of ``m``.

    >>> t2 = flint.fmpq_poly([-2, 0, 1])                  # K = Q(sqrt 2), t = sqrt 2
    >>> q = lambda *c: flint.fmpq_poly(list(c))
    >>> number_field_gcd([q(-2), q(0), q(1)], [q(0, -1), q(1)], t2)   # x^2 - 2 and x - t
    [(-1)*x, 1]
    """
    A = _trimmed([c % m for c in A])
    B = _trimmed([c % m for c in B])
    while B:
        inv = field_inverse(B[-1], m)
        B = [(c * inv) % m for c in B]             # monic: the remainders stay small
        while len(A) >= len(B):
            lead, shift = A[-1], len(A) - len(B)
            A = _trimmed([(A[k] - (lead * B[k - shift] if k >= shift else 0)) % m
                          for k in range(len(A) - 1)])
        A, B = B, A
    if not A:
        return []
    inv = field_inverse(A[-1], m)
    return [(c * inv) % m for c in A]


def field_value(c: flint.fmpq_poly, x: flint.arb | flint.acb) -> flint.acb:
    """The element ``c`` of ``Q[t]/(m)`` at the root ``x`` (a ball) of ``m``.

    >>> root2 = flint.arb(2).sqrt()
    >>> field_value(flint.fmpq_poly([1, 1]), root2).real.contains(root2 + 1)     # 1 + sqrt 2
    True
    """
    return flint.acb_poly([flint.acb(flint.fmpq(k)) for k in c.coeffs()])(flint.acb(x))

"""Exact multivariate polynomials (python-flint ``fmpq_mpoly``): rings, normal forms, text form.

The slice ring has the variables of the paper's equations (16)-(17): ``a = tan(alpha/2)``,
``t = tan(theta1/2)``, the altitude ``h`` and ``r = rho1``. The direct-kinematics ring has
``a``, ``h`` and the squared leg lengths ``R1, R2, R3``.

>>> a, t, h, r = SLICE.gens()
>>> normalize(-6 * a * t + 4 * h)
3*a*t - 2*h
>>> strip_factor((1 + a**2)**2 * (t - 1), 1 + a**2)
(t - 1, 2)
"""
from __future__ import annotations

from fractions import Fraction

import flint

SLICE = flint.fmpq_mpoly_ctx.get(("a", "t", "h", "r"), "lex")
DK = flint.fmpq_mpoly_ctx.get(("a", "h", "R1", "R2", "R3"), "lex")

# Trigonometric degree of each kernel piece in (cos theta1, sin theta1) and in (cos alpha,
# sin alpha). The kernel polynomials keep their factors 1+a^2, 1+t^2 (none for a generic
# geometry), so their formal degree in a and in t is twice this: the coefficient of that power
# is the polynomial on the circle alpha = 180 (theta1 = 180) degrees, where the tan-half
# parameter is infinite (used by the completeness proof). Here, not in derive, so that the
# stages that only read polynomials import no sympy.
KERNEL_TRIG_DEGREES = {"J": 2, "K": 3, "K2": 3}
KERNEL_FORMAL_DEGREES = {n: 2 * d for n, d in KERNEL_TRIG_DEGREES.items()}
VARIABLE_MEANING = {
    "a": "tan(alpha/2)",
    "t": "tan(theta1/2)",
    "h": "altitude of the platform from B3",
    "r": "rho1",
    "R1": "rho1^2",
    "R2": "rho2^2",
    "R3": "rho3^2",
}


def fmpq(x: Fraction | int) -> flint.fmpq:
    """A Fraction (or int) as flint's exact rational."""
    x = Fraction(x)
    return flint.fmpq(x.numerator, x.denominator)


def normalize(p: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    """The unique associate of ``p`` with coprime integer coefficients and positive leading term."""
    if p.is_zero():
        return p
    coeffs = p.coeffs()
    # gcd and lcm in flint's integers: converting 3000 coefficients of 300 digits to Python
    # ints took most of the time
    num, den = flint.fmpz(0), flint.fmpz(1)
    for c in coeffs:
        num = num.gcd(c.p)
        if c.q != 1:
            den = den.lcm(c.q)
    sign = -1 if coeffs[0] < 0 else 1
    return p * flint.fmpq(sign * den, num)


def strip_factor(p: flint.fmpq_mpoly, f: flint.fmpq_mpoly) -> tuple[flint.fmpq_mpoly, int]:
    """Divide ``p`` by ``f`` as often as it divides exactly; return the quotient and the count."""
    k = 0
    while not p.is_zero():
        q, rem = divmod(p, f)
        if not rem.is_zero():
            break
        p, k = q, k + 1
    return p, k


def degree(p: flint.fmpq_mpoly, var: str) -> int:
    """Degree of ``p`` in the variable named ``var`` (-1 for the zero polynomial)."""
    if p.is_zero():
        return -1
    return int(p.degrees()[p.context().variable_to_index(var)])


def degrees(p: flint.fmpq_mpoly) -> dict[str, int]:
    """Degrees in every variable of ``p``'s ring, by name."""
    names = p.context().names()
    if p.is_zero():
        return {n: -1 for n in names}
    return {n: int(d) for n, d in zip(names, p.degrees())}


def to_text(p: flint.fmpq_mpoly) -> str:
    """One term per line, exact rational coefficients, in flint's (deterministic) term order:
    ``+ 3/4*a^2*t``, ``- 1*h``, ``+ 5``.

    Made from flint's own printing (``3/4*a^2*t - h + 5``: the same terms, order and monomials;
    a coefficient 1 left out), half the time of printing term by term."""
    if p.is_zero():
        return "0"
    s = str(p)
    s = ("- " + s[1:] if s.startswith("-") else "+ " + s).replace(" + ", "\n+ ").replace(
        " - ", "\n- ")
    # a monomial alone (no digit after the sign): its coefficient 1 written
    return "\n".join([t if t[2].isdigit() else f"{t[:2]}1*{t[2:]}" for t in s.split("\n")])


def from_text(text: str, ctx: flint.fmpq_mpoly_ctx) -> flint.fmpq_mpoly:
    """Inverse of :func:`to_text` (also reads any polynomial flint can parse)."""
    body = " ".join(line for line in text.splitlines() if line and not line.startswith("#"))
    body = body.strip()
    if body.startswith("+"):
        body = body[1:]
    return flint.fmpq_mpoly(body, ctx)


def univariate(p: flint.fmpq_mpoly, var: str) -> list[flint.fmpq_mpoly]:
    """Coefficients of ``p`` as a polynomial in ``var`` (index = power), in ``p``'s ring."""
    ctx = p.context()
    i = ctx.variable_to_index(var)
    n = degree(p, var)
    buckets: list[dict] = [dict() for _ in range(n + 1)]
    for exps, c in p.terms():
        e = list(exps)
        k = e[i]
        e[i] = 0
        buckets[k][tuple(e)] = c
    return [ctx.from_dict(b) if b else ctx.from_dict({}) for b in buckets]


def reverse_in(p: flint.fmpq_mpoly, var: str, formal_degree: int | None = None) -> flint.fmpq_mpoly:
    """``var^d p(1/var)`` with ``d`` the (formal) degree in ``var``: the chart at infinity of a
    tan-half parameter (``1/tan(x/2) = cot(x/2)``, zero at ``x = 180`` degrees).

    >>> a, t, h, r = SLICE.gens()
    >>> reverse_in(a**2 * t + 3 * t**2, "t")
    a^2*t + 3
    """
    ctx = p.context()
    i = ctx.variable_to_index(var)
    d = degree(p, var) if formal_degree is None else formal_degree
    out = {}
    for exps, c in p.terms():
        e = list(exps)
        e[i] = d - e[i]
        out[tuple(e)] = c
    return ctx.from_dict(out)

"""Stage ``roots``: certified isolation of the real roots of ``Q(t, h)`` at the exact altitude.

``h = sqrt(h2)`` is irrational in general, so the roots are isolated on an exact rational
polynomial: with ``Q = Qe(t, h^2) + h Qo(t, h^2)``, the norm ``N = Qe^2 - h2 Qo^2`` has the real
roots of ``Q(t, +h)`` and of ``Q(t, -h)``. ``fmpz_poly.complex_roots`` isolates them with
certified balls (a real root comes back with imaginary part exactly 0, so the count of real
roots is exact), and ball evaluation at ``+h`` and ``-h`` tells to which sign each belongs. Common
roots of ``Qe`` and ``Qo`` (roots for both signs) are taken out exactly first.

A drop of the degree of ``Q(t, h)`` in ``t`` means a root at ``t = infinity``
(``theta1 = 180`` degrees), reported as such.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import flint

from ..algebra.norms import rational_sqrt
from ..core.artifacts import read_poly, read_table, write_sidecar, write_table
from ..core.balls import (arb_q, ball_from_text, ball_text, display, escalated, h_ball,
                          half_angle_to_degrees, radius, refine_real_root, squarefree_part,
                          working_digits)
from ..core.errors import CertificationError
from ..core.geometry import Geometry
from ..core.polys import SLICE, fmpq, univariate


@dataclass
class RealRoot:
    """A real root ``t = tan(theta1/2)`` of ``Q(., h)`` (``t is None`` for ``t = infinity``)."""

    t: flint.arb | None
    multiplicity: int

    @property
    def theta1_deg(self) -> flint.arb:
        if self.t is None:
            return flint.arb(180)
        return half_angle_to_degrees(self.t)


def split_in_h(Q: flint.fmpq_mpoly, h2: Fraction) -> tuple[flint.fmpq_poly, flint.fmpq_poly]:
    """``Q(t, h) = Qe(t) + h Qo(t)`` modulo ``h^2 = h2``, as univariate rational polynomials."""
    coeffs_h = univariate(Q, "h")
    e = flint.fmpq_poly([])
    o = flint.fmpq_poly([])
    h2q = fmpq(h2)
    for k, ck in enumerate(coeffs_h):
        ct = _as_univariate_t(ck)
        if k % 2 == 0:
            e += ct * h2q ** (k // 2)
        else:
            o += ct * h2q ** (k // 2)
    return e, o


def _as_univariate_t(p: flint.fmpq_mpoly) -> flint.fmpq_poly:
    """A polynomial of the slice ring that involves ``t`` only, as an ``fmpq_poly``."""
    it = SLICE.variable_to_index("t")
    coeffs: dict[int, flint.fmpq] = {}
    for exps, c in p.terms():
        if any(e for i, e in enumerate(exps) if i != it):
            raise ValueError("polynomial involves more than t")
        coeffs[exps[it]] = c
    n = max(coeffs, default=-1)
    return flint.fmpq_poly([coeffs.get(i, 0) for i in range(n + 1)])


def _real_roots(p: flint.fmpq_poly, digits: int) -> list[tuple[flint.arb, int]]:
    """Certified real roots of a rational polynomial with multiplicities, refined to
    ``10^-digits``."""
    if p.degree() <= 0:
        return []
    sqf = squarefree_part(p)
    out = []
    for z, m in flint.fmpz_poly([int(c) for c in (p * p.denom()).coeffs()]).complex_roots():
        if z.imag.is_zero():
            out.append((refine_real_root(sqf, z.real, digits), m))
    out.sort(key=lambda rm: float(rm[0].mid()))
    return out


def real_roots_of_Q(Q: flint.fmpq_mpoly, h2: Fraction, digits: int) -> list[RealRoot]:
    """All real roots of ``Q(t, +sqrt(h2))``, certified, at ``digits`` decimal digits."""
    with working_digits(digits):
        h = h_ball(h2)
        e, o = split_in_h(Q, h2)
        roots: list[RealRoot] = []
        hq = rational_sqrt(h2)
        if hq is not None:  # h rational (e.g. a flat platform): Q(t, h) is exact
            exact = e + o * fmpq(hq)
            roots = [RealRoot(t, m) for t, m in _real_roots(exact, digits)]
            full_degree = exact.degree()
        else:
            common = e.gcd(o) if not o.is_zero() else e
            for t, m in _real_roots(common, digits):
                roots.append(RealRoot(t, m))
            e_red, o_red = (e / common, o / common) if common.degree() > 0 else (e, o)
            norm = e_red * e_red - fmpq(h2) * o_red * o_red
            for t, m in _real_roots(norm, digits):
                plus = _eval_poly(e_red, t) + h * _eval_poly(o_red, t)
                minus = _eval_poly(e_red, t) - h * _eval_poly(o_red, t)
                if plus.contains(0) and not minus.contains(0):
                    roots.append(RealRoot(t, m))
                elif not plus.contains(0) and minus.contains(0):
                    continue
                else:
                    raise CertificationError(
                        f"cannot tell whether the root {t} of the norm of Q belongs to +h or -h "
                        f"at {digits} digits; raise precision_digits")
            full_degree = max(e.degree(), o.degree())
        nominal = max(Q.degrees()[SLICE.variable_to_index("t")], 0)
        if full_degree < nominal:  # roots at t = infinity: theta1 = 180 degrees
            roots.append(RealRoot(None, int(nominal - full_degree)))
        roots.sort(key=lambda r: float(r.theta1_deg.mid()))
        return roots


def _eval_poly(p: flint.fmpq_poly, x: flint.arb) -> flint.arb:
    return flint.arb_poly([arb_q(c) for c in p.coeffs()])(x) if p.degree() >= 0 else flint.arb(0)


def run(Q: str, geometry: Geometry, digits: int, method: str, table: str, sidecar: str) -> dict:
    """The stage: the certified real roots of ``Q`` at the geometry's exact ``h``, at ``digits``
    or, where that does not decide, at the next precision of
    :func:`rpr3alg.core.balls.precision_ladder` (the sidecar records the precision used)."""
    h2 = geometry.h2
    Q_path, Q = Q, read_poly(Q, SLICE)
    roots, used, tried = escalated(lambda d: real_roots_of_Q(Q, h2, d), digits,
                                   f"roots of Q at h^2 = {h2}")
    with working_digits(used):
        rows = []
        for i, rt in enumerate(roots, 1):
            th = rt.theta1_deg
            rows.append({"root": i, "theta1_deg": display(th), "theta1_radius": f"{radius(th):.3e}",
                         "multiplicity": rt.multiplicity,
                         "t": "inf" if rt.t is None else ball_text(rt.t, used + 5)})
    write_table(table, rows, ["root", "theta1_deg", "theta1_radius", "multiplicity", "t"])
    write_sidecar(sidecar, "roots",
                  {"h2": str(h2), "precision_digits": digits, "method": method}, inputs=[Q_path],
                  outputs=[table],
                  summary={"real_roots": len(roots), "digits_used": used,
                           "digits_tried": list(tried)})
    return {"real_roots": len(roots), "digits_used": used}


def read_roots(path: str) -> list[flint.arb | None]:
    """The root balls of a ``roots.csv`` (None for ``t = infinity``)."""
    return [None if row["t"] == "inf" else ball_from_text(row["t"]) for row in read_table(path)]

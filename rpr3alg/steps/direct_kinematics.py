"""Direct kinematics of the 3-RPR: all assembly modes for given leg lengths.

``B1 = (x, y)`` is eliminated linearly from the differences of the three circle equations
``|B_i - A_i|^2 = rho_i^2`` and substituted into ``|B1|^2 = rho1^2``: a polynomial of degree 6 in
``a = tan(alpha/2)`` (:func:`rpr3alg.steps.derive.direct_kinematics`). Its real roots are the assembly
modes; a drop of degree is a mode with ``alpha = 180`` degrees.

Roots are isolated with ball arithmetic, real ones recognised by the conjugate test; Pellet's
test counts the roots in a small disk (the triple-solution check of the paper's step 7).
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import flint

from ..core.balls import (arb_q, chart_angle, evaluate, h_ball, is_real_root, reversed_poly,
                          rotated_poly, specialize, to_degrees, working_digits)
from ..core.checks import leg_length
from ..core.errors import CertificationError, DegenerateError
from ..core.geometry import Geometry, mirror_congruent
from ..core.polys import fmpq

LINEAR = flint.fmpq_mpoly_ctx.get(("ca", "sa", "h", "R1", "R2", "R3"), "lex")


@dataclass
class Pose:
    """One assembly mode: platform orientation ``alpha``, leg-1 direction ``theta1`` and
    ``B1``, all balls (radians)."""

    alpha: flint.arb
    theta1: flint.arb
    x: flint.arb
    y: flint.arb


@lru_cache(maxsize=None)
def _sextic(g: Geometry) -> flint.fmpq_mpoly:
    from . import derive      # sympy, imported only where a derivation is needed
    return derive.direct_kinematics(g)


def _sin_squared_reduced(q: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    """``q`` with ``sa^2`` replaced by ``1 - ca^2`` (``q`` of degree at most 2 in ``sa``)."""
    ca = LINEAR.gens()[0]
    out = LINEAR.from_dict({})
    for exps, c in q.terms():
        if exps[1] == 2:
            out += LINEAR.from_dict({(exps[0], 0, *exps[2:]): c}) * (1 - ca**2)
        else:
            out += LINEAR.from_dict({tuple(exps): c})
    return out


@lru_cache(maxsize=None)
def _cramer(g: Geometry) -> tuple[flint.fmpq_mpoly, flint.fmpq_mpoly, flint.fmpq_mpoly]:
    """``(Dx, Dy, D)`` of the linear system for ``B1``, geometry substituted: the system of
    :func:`rpr3alg.steps.derive.direct_kinematics_symbolic`, formed in flint (no sympy for the
    stages that only solve the direct kinematics; the same polynomials, as its test checks).

    The circle of leg ``k`` less that of leg 1 is linear in ``B1 = (x, y)``:
    ``2 u_k x + 2 v_k y + (u_k^2 + v_k^2)|_{sa^2 = 1 - ca^2} - R_k + R1`` with
    ``(u_k, v_k) = B_k - B1 - A_k``."""
    ca, sa, h, R1, R2, R3 = LINEAR.gens()
    d1, p, A2x, A3x, A3y = (fmpq(x) for x in (g.d1, g.p, g.A2x, g.A3x, g.A3y))
    uv = [(d1 * ca - A2x, d1 * sa), (p * ca - h * sa - A3x, p * sa + h * ca - A3y)]
    m = [(2 * u, 2 * v) for u, v in uv]
    rhs = [-(_sin_squared_reduced(u * u + v * v) - R + R1) for (u, v), R in zip(uv, (R2, R3))]
    D = m[0][0] * m[1][1] - m[0][1] * m[1][0]
    Dx = rhs[0] * m[1][1] - m[0][1] * rhs[1]
    Dy = m[0][0] * rhs[1] - rhs[0] * m[1][0]
    return Dx, Dy, D


def sextic_at(g: Geometry, h: flint.arb, R1, R2, R3,
              poly: flint.fmpq_mpoly | None = None) -> flint.acb_poly:
    """The direct-kinematics polynomial in ``a`` with ``h`` and ``R_i = rho_i^2`` set to balls
    (``poly``: the sextic of ``g`` if already at hand, e.g. read from the derive artifact)."""
    return specialize(poly if poly is not None else _sextic(g), "a",
                      {"h": h, "R1": R1, "R2": R2, "R3": R3})


def exact_sextic(g: Geometry, R1: Fraction, R2: Fraction, R3: Fraction,
                 poly: flint.fmpq_mpoly | None = None) -> tuple[flint.fmpq_poly, flint.fmpq_poly]:
    """The sextic for rational squared leg lengths, exactly, as ``e(a) + h o(a)`` modulo
    ``h^2 = h2`` (``poly``: the sextic of ``g`` if already at hand, as in :func:`sextic_at`)."""
    P = poly if poly is not None else _sextic(g)
    sub = P.subs({"R1": flint.fmpq(R1.numerator, R1.denominator),
                  "R2": flint.fmpq(R2.numerator, R2.denominator),
                  "R3": flint.fmpq(R3.numerator, R3.denominator)})
    h2 = flint.fmpq(g.h2.numerator, g.h2.denominator)
    e = [flint.fmpq(0)] * 7
    o = [flint.fmpq(0)] * 7
    for (ka, kh, *_), c in sub.terms():
        if kh % 2 == 0:
            e[ka] += c * h2 ** (kh // 2)
        else:
            o[ka] += c * h2 ** (kh // 2)
    return flint.fmpq_poly(e), flint.fmpq_poly(o)


def leg_lengths(g: Geometry, rho1, alpha: flint.arb, theta1: flint.arb
                ) -> tuple[flint.arb, flint.arb]:
    """Inverse kinematics in the slice, equation (9): ``(rho2, rho3)`` of ``(alpha, theta1)``."""
    R2, R3 = squared_leg_lengths(g, rho1, alpha, theta1)
    return _sqrt_nonnegative(R2), _sqrt_nonnegative(R3)


def _sqrt_nonnegative(x: flint.arb) -> flint.arb:
    """``sqrt(x)`` for a ball around a square (a ball reaching below 0 from rounding, at a leg
    of length 0, gives ``[0, sqrt(upper)]`` instead of nan)."""
    if x > 0:
        return x.sqrt()
    return flint.arb(0).union(x.upper().sqrt() if x.upper() > 0 else flint.arb(0))


def leg_vectors(g: Geometry, rho1, alpha: flint.arb, theta1: flint.arb
                ) -> tuple[tuple[flint.arb, flint.arb], tuple[flint.arb, flint.arb]]:
    """The leg vectors ``B2 - A2`` and ``B3 - A3`` of ``(alpha, theta1)`` in the slice ``rho1``
    (equations (8)-(9)), as balls."""
    h = h_ball(g.h2)
    r = flint.arb(rho1) if not isinstance(rho1, Fraction) else arb_q(rho1)
    c1, s1, ca, sa = theta1.cos(), theta1.sin(), alpha.cos(), alpha.sin()
    x2 = r * c1 + arb_q(g.d1) * ca - arb_q(g.A2x)
    y2 = r * s1 + arb_q(g.d1) * sa
    p = arb_q(g.p)
    x3 = r * c1 + p * ca - h * sa - arb_q(g.A3x)
    y3 = r * s1 + p * sa + h * ca - arb_q(g.A3y)
    return (x2, y2), (x3, y3)


def squared_leg_lengths(g: Geometry, rho1, alpha: flint.arb, theta1: flint.arb
                        ) -> tuple[flint.arb, flint.arb]:
    """``(rho2^2, rho3^2)`` of ``(alpha, theta1)`` in the slice ``rho1``, equation (9)."""
    (x2, y2), (x3, y3) = leg_vectors(g, rho1, alpha, theta1)
    return x2 * x2 + y2 * y2, x3 * x3 + y3 * y3


def _pose(g: Geometry, alpha: flint.arb, h, R1, R2, R3) -> Pose:
    Dx, Dy, D = _cramer(g)
    vals = [alpha.cos(), alpha.sin(), h, R1, R2, R3]
    dd = evaluate(D, vals).real
    if dd.contains(0):
        raise CertificationError("direct kinematics: the linear system for B1 is singular")
    x = evaluate(Dx, vals).real / dd
    y = evaluate(Dy, vals).real / dd
    return Pose(alpha=alpha, theta1=flint.arb.atan2(y, x), x=x, y=y)


def assembly_modes(g: Geometry, rho1: Fraction, rho2: Fraction, rho3: Fraction,
                   digits: int = 30, sextic: flint.fmpq_mpoly | None = None) -> list[Pose]:
    """All real direct-kinematic solutions for exact leg lengths, certified.

    Raises :class:`CertificationError` at (or too near) a singularity, where roots coincide, and
    :class:`DegenerateError` for a base mirror-congruent to the platform (a congruent one is
    deflated exactly: :func:`rpr3alg.steps.derive.degenerate_design`).
    Leg lengths are exact (Fraction, int or decimal text), checked as in the config.
    ``sextic``: the direct-kinematics polynomial of ``g`` if already at hand (the derive
    artifact ``DK``), else derived (with sympy: a quarter of a second to import).
    """
    rho1, rho2, rho3 = (leg_length(x, k, allow_zero=True)
                        for x, k in ((rho1, "rho1"), (rho2, "rho2"), (rho3, "rho3")))
    if mirror_congruent(g):
        raise DegenerateError(f"geometry {g.name}: the base is the mirror image of the platform, "
                              "so the linear system for B1 is singular at every alpha and the "
                              "sextic does not give the assembly modes; rpr3alg does not count "
                              "them for such a geometry")
    with working_digits(digits):
        R1, R2, R3 = (x ** 2 for x in (rho1, rho2, rho3))
        h = h_ball(g.h2)
        e, o = exact_sextic(g, R1, R2, R3, sextic)
        lead_zero = e.coeffs()[6:7] in ([], [0]) and (o.degree() < 6)
        f = flint.acb_poly([flint.acb(arb_q(Fraction(int(c.p), int(c.q))))
                            for c in e.coeffs()]) + h * flint.acb_poly(
            [flint.acb(arb_q(Fraction(int(c.p), int(c.q)))) for c in o.coeffs()])
        if f.degree() < 0:
            raise CertificationError("direct kinematics polynomial vanishes identically")
        if f.coeffs()[-1].contains(0):
            raise CertificationError("direct kinematics: leading coefficient not decided")
        try:
            zs = f.roots(tol=flint.arb(10) ** (-digits // 2), maxprec=flint.ctx.prec * 8)
        except ValueError as exc:
            raise CertificationError(f"direct kinematics: roots not isolated ({exc}); the leg "
                                     "lengths are at or too near a singularity") from exc
        poses = []
        for z in zs:
            if is_real_root(z, zs):
                poses.append(_pose(g, 2 * z.real.atan(), h, arb_q(R1), arb_q(R2), arb_q(R3)))
        if lead_zero or f.degree() < 6:
            poses.append(_pose(g, flint.arb.pi(), h, arb_q(R1), arb_q(R2), arb_q(R3)))
        poses.sort(key=lambda q: float(q.alpha.mid()))
        return poses


def count_assembly_modes(g: Geometry, rho1: Fraction, rho2: Fraction, rho3: Fraction,
                         digits: int = 30) -> int:
    """Number of real direct-kinematic solutions (0, 2, 4 or 6)."""
    return len(assembly_modes(g, rho1, rho2, rho3, digits))


def taylor_coefficients(f: flint.acb_poly, center: flint.acb) -> list[flint.acb]:
    """Coefficients of ``f(center + z)`` in ``z``."""
    out = []
    d = f
    fact = flint.acb(1)
    for k in range(f.degree() + 1):
        if k:
            fact *= k
        out.append(d(center) / fact)
        d = d.derivative()
    return out


def pellet_count(f: flint.acb_poly, center: flint.acb, radius: flint.arb) -> int | None:
    """Pellet's test: if ``|c_k| r^k > sum_{j != k} |c_j| r^j`` for the Taylor coefficients at
    ``center``, exactly ``k`` roots (with multiplicity) lie in the disk of radius ``r``.
    Returns that ``k``, or None when no ``k`` passes."""
    c = taylor_coefficients(f, center)
    mags = [abs(cj) * radius ** j for j, cj in enumerate(c)]
    total = sum(mags, flint.arb(0))
    for k, mk in enumerate(mags):
        if mk > total - mk:
            return k
    return None


def shared_factor(g: Geometry, rho1: Fraction) -> flint.fmpq_poly | None:
    """A factor with real roots in ``a`` that the direct-kinematics sextic of the slice has at
    *every* pair of leg lengths (its roots are no assembly modes but points where the linear
    system for ``B1`` is singular whatever the legs, e.g. ``a^2`` for congruent base and
    platform), or None.

    Found exactly: the gcd of the sextic's norms ``e^2 - h^2 o^2`` at three rational pairs of
    leg lengths. A generic geometry gives None.

    The sextic of a congruent design comes deflated from the derivation
    (:func:`rpr3alg.steps.derive.degenerate_design`): none is left there. A base mirror-congruent
    to the platform (``A3y = -h``) keeps one: its linear system is singular at every ``alpha``.

    >>> c = Geometry.from_text("c", {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5",
    ...                              "d3": "3"})
    >>> shared_factor(c, Fraction(2)) is None
    True
    >>> m = Geometry.from_text("m", {"A2x": "4", "A3x": "0", "A3y": "-3", "d1": "4", "d2": "5",
    ...                              "d3": "3"})
    >>> shared_factor(m, Fraction(2)) is not None
    True
    """
    h2 = flint.fmpq(g.h2.numerator, g.h2.denominator)
    R1 = Fraction(rho1) ** 2
    size = max(abs(g.A2x), abs(g.A3x), abs(g.A3y), g.d1, g.d2, g.d3, Fraction(rho1))
    common = None
    for u, v in ((Fraction(1, 3), Fraction(2, 7)), (Fraction(5, 11), Fraction(3, 13)),
                 (Fraction(7, 17), Fraction(9, 19))):
        e, o = exact_sextic(g, R1, (u * size) ** 2, (v * size) ** 2)
        norm = e * e - h2 * o * o
        if norm == 0:
            return None     # the sextic vanishes identically there: not this kind of degeneracy
        common = norm if common is None else common.gcd(norm)
        if common.degree() < 1:
            return None
    # only real orientations matter: a shared pair of complex roots (similar designs) leaves
    # the count of the real ones intact
    num = common.numer()
    if not any(z.imag == 0 for z, _ in num.complex_roots()):
        return None
    return common


def degenerate_sextic_reason(g: Geometry, rho1: Fraction) -> str | None:
    """Why the assembly modes of the slice cannot be counted by the sextic, or None."""
    f = shared_factor(g, rho1)
    if f is None:
        return None
    factor = str(f).replace("x", "a")
    return (f"the direct kinematics sextic has the factor {factor} (a = tan(alpha/2)) at every pair "
            "of leg lengths of the slice: its roots are no assembly modes but orientations where "
            "the linear system for B1 is singular whatever the legs, as for a base "
            "mirror-congruent to the platform (singular at every alpha; a directly congruent "
            "one is deflated exactly, rpr3alg.steps.derive.degenerate_design). rpr3alg does not "
            "count the assembly modes of such a geometry")


# --- the triple-solution check of step 7 ------------------------------------------------------

@dataclass
class CuspCheck:
    """The verdict of the triple-solution check on one couple."""

    a: flint.arb
    t: flint.arb | None
    alpha_deg: flint.arb
    theta1_deg: flint.arb
    rho2: flint.arb
    rho3: flint.arb
    multiplicity: int            # roots of the sextic in the disk (3 for a cusp)
    disk_radius: flint.arb

    @property
    def is_cusp(self) -> bool:
        return self.multiplicity == 3


def disk_radii(digits: int, a: flint.arb) -> list[flint.arb]:
    """Radii of the inclusion disks to try, relative to ``max(1, |a|)``: far above the cluster
    radius ``~10^(-digits/3)`` of a triple root known to ``10^-digits``, far below the distance
    to the other roots. The first, ``10^(-digits/6)``, decides in the cases met so far."""
    scale = max(flint.arb(1), abs(a).upper())
    return [flint.arb(10) ** (-max(digits // k, 2)) * scale for k in (6, 5, 8, 12)]


def triple_solution_check(g: Geometry, rho1, a: flint.arb, t: flint.arb | None,
                          digits: int, sextic: flint.fmpq_mpoly | None = None,
                          chart: str = "a") -> CuspCheck:
    """Run Pellet's test on the sextic at the joint values of the couple ``(a, t)``.

    ``chart = "1/a"`` when ``a`` holds ``cot(alpha/2)`` (alpha near 180 degrees): the test then
    runs on the reversed sextic; ``"a+90"`` when ``a`` holds ``tan((alpha - 90 deg)/2)``: on the
    rotated sextic; ``t = None`` is ``theta1 = 180`` degrees. Raises
    :class:`CertificationError` when no disk radius decides the number of roots (the balls are
    too wide: raise ``precision_digits``)."""
    h = h_ball(g.h2)
    alpha = chart_angle(a, chart)
    theta1 = flint.arb.pi() if t is None else 2 * t.atan()
    R2, R3 = squared_leg_lengths(g, rho1, alpha, theta1)
    rho2, rho3 = _sqrt_nonnegative(R2), _sqrt_nonnegative(R3)
    r1 = arb_q(rho1)
    # the squared lengths themselves: a leg of length 0 (B_i = A_i) keeps a finite ball
    f = sextic_at(g, h, r1 * r1, R2, R3, sextic)
    if chart == "1/a":
        f = reversed_poly(f, 6)
    elif chart == "a+90":
        f = rotated_poly(f, 6)
    # Pellet's count is a proof for each disk: 3 roots in a disk far smaller than the distance
    # to the others (and far larger than the ball of a) is the triple solution; fewer than 3
    # in a disk larger than the cluster radius 10^(-digits/3) proves there is none. More than 3
    # proves nothing (a fourth solution close by, as near congruent designs have): a smaller
    # disk may still separate it, else the precision is not enough.
    more: list[tuple[int, flint.arb]] = []       # disks holding more than 3: no verdict
    for disk in disk_radii(digits, a):
        k = pellet_count(f, flint.acb(a), disk)
        if k is not None and k <= 3:
            return CuspCheck(a=a, t=t, alpha_deg=to_degrees(alpha), theta1_deg=to_degrees(theta1),
                             rho2=rho2, rho3=rho3, multiplicity=k, disk_radius=disk)
        if k is not None:
            more.append((k, disk))
    where = (f"alpha = {float(to_degrees(alpha).mid()):.6f} deg, "
             f"theta1 = {float(to_degrees(theta1).mid()):.6f} deg")
    if more:
        k, disk = min(more, key=lambda kr: kr[1])
        raise CertificationError(
            f"triple-solution check undecided at {where} with {digits} digits: {k} solutions of "
            f"the direct kinematics lie within {float(disk.mid()):.1e} of the couple (a "
            "fourth one too close to tell from the three of a cusp, as in designs near a "
            "congruent or similar base and platform); raise precision_digits")
    raise CertificationError(
        f"triple-solution check undecided at {where} with {digits} digits; raise "
        "precision_digits")

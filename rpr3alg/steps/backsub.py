"""Stage ``backsub``: steps 5'-6' of the paper, back-substitution for ``alpha`` and the E1 test.

For each real root ``t_i`` of ``Q``, the quartic ``F1(a, t_i, h)`` (16) has its four complex roots
isolated in balls, and ``E1`` (17) is evaluated on each. Why the verdict is a proof: ``t_i`` is an
exact root of ``Q``, which divides ``Res_a(F1, E1)``, so (with the leading coefficient of ``F1``
nonzero at ``t_i``) ``E1`` vanishes at one of the four roots at least. When exactly one root has
an ``E1`` enclosure containing 0 and the three others exclude 0, that root is the common root of
``F1`` and ``E1``, certified; it is a couple ``(alpha, theta1)`` when it is real.

When ``F1(., t_i)`` is squareful (its roots cannot be isolated), the common root is taken from the
first subresultant ``S1 = s11 a + s10`` of ``F1`` and ``E1`` at ``t_i``: if ``s11`` excludes 0,
the gcd has degree 1 and its root ``-s10/s11`` is the unique common root.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from typing import Callable

import flint

from ..algebra import first_subresultant, rational_sqrt
from ..core.artifacts import read_poly, write_sidecar, write_table
from ..core.balls import (BivariateBalls, arb_q, ball_text, chart_angle, choose_chart, display,
                          h_ball, is_real_root, to_degrees, working_digits)
from ..core.errors import CertificationError, DegenerateError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import SLICE, degree, fmpq, reverse_in
from .resultant import ROUTES
from .roots import read_roots


def test_pair(route: str, flat: bool) -> tuple[str, str, str]:
    """The pair ``(curve, condition)`` back-substitution uses, and a note on the choice.

    For a flat platform (``h = 0``) the constraint Jacobian is singular everywhere and McAree's
    ``E1`` contains ``F1^2`` at ``h = 0``: it vanishes on the whole singular curve and cannot
    tell cusps apart. ``Q`` (computed with ``h`` symbolic) is still right, so the couples are then
    decided by the kernel-tangency condition ``K``, which stays meaningful at ``h = 0``.
    """
    if route == "paper" and flat:
        return "F1", "K", ("flat platform: E1 vanishes on the whole singular curve at h = 0, "
                           "couples decided by the kernel condition K")
    f, g = ROUTES[route]
    return f, g, ""


@dataclass
class Candidate:
    """A root ``a`` of ``F1(., t_i)`` and the verdict of the E1 test."""

    root: int                  # index of t_i in roots
    a: flint.acb
    real: bool
    E1: flint.acb
    verdict: str               # "couple", "E1 != 0", "common root not real", ...
    technique: str = "roots of F1"  # how the root was found (column ``method`` of couples.csv)
    chart: str = "a"           # "a": a = tan(alpha/2); "1/a": a holds cot(alpha/2)

    @property
    def alpha(self) -> flint.arb:
        """The angle alpha (radians) of a real candidate."""
        return chart_angle(self.a.real, self.chart)


@dataclass
class Backsub:
    candidates: list[Candidate] = field(default_factory=list)

    @property
    def couples(self) -> list[Candidate]:
        return [c for c in self.candidates if c.verdict == "couple"]


def _roots(f: flint.acb_poly, digits: int) -> list[flint.acb]:
    return f.roots(tol=flint.arb(10) ** (-digits), maxprec=flint.ctx.prec * 4)


def check_irreducible_curve(F1: flint.fmpq_mpoly, h2, rho1) -> None:
    """Raise :class:`DegenerateError` when the singular curve ``F1 = 0`` of the slice splits.

    With ``h`` rational (always so for similar base and platform, the paper's references 9-10),
    ``F1(a, t, h, rho1)`` is a rational polynomial of ``(a, t)`` and is factored exactly. A split
    curve (e.g. the whole line ``alpha = 0`` singular, the platform homothetic to the base) makes
    the cusp conditions degenerate on its common points: the slice is reported, not guessed."""
    root = rational_sqrt(Fraction(h2))
    if root is None:
        return  # h irrational: F1 is irreducible in Q[a, t, h] (checked by the factor stage)
    hq = fmpq(root)
    c, fs = F1.subs({"h": hq, "r": fmpq(rho1)}).factor()
    a, t = SLICE.gens()[:2]
    fs = [(f, m) for f, m in fs if f not in (1 + a**2, 1 + t**2)]  # no real points
    if len(fs) > 1 or any(m > 1 for _, m in fs):
        parts = " * ".join(f"({f})^{m}" if m > 1 else f"({f})" for f, m in fs)
        raise DegenerateError(
            f"the singular curve splits at h = {hq}, rho1 = {rho1}: F1 = {parts}. Whole curves "
            "of the slice are singular (as for similar base and platform triangles, the paper's "
            "references 9-10, where no assembly-mode change avoids a singularity), and the cusp "
            "conditions degenerate where the pieces meet; rpr3alg does not report cusps for such "
            "a geometry")


def candidates_at(F_tab: BivariateBalls, E_tab: BivariateBalls, i: int, t, m: int, n: int,
                  digits: int) -> list[Candidate] | None:
    """The four roots of ``F1(., t)`` (``t`` a ball, ``arb(0)`` in the chart ``1/t``) with the
    verdict of the E1 test on each: ``"E1 != 0"`` (proved) or ``"?"`` (the enclosure of ``E1``
    contains 0). None when ``F1(., t)`` is squareful (its roots cannot be isolated)."""
    charted = choose_chart(F_tab.at(t), E_tab.at(t), m, n)
    if charted is None:
        raise CertificationError(f"root {i}: F1(., t) loses its degree in every chart of alpha "
                                 "(0, 180 and 90 degrees); raise precision_digits")
    f, g, chart = charted
    try:
        zs = _roots(f, digits)
    except ValueError:
        return None
    found = []
    for z in zs:
        e = g(z)
        found.append(Candidate(i, z, is_real_root(z, zs), e,
                               "E1 != 0" if not e.contains(0) else "?", chart=chart))
    return found


def backsubstitute(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, roots: list,
                   h: flint.arb, rho1: flint.arb, digits: int) -> Backsub:
    """Steps 5'-6' for every real root ``t_i`` of ``Q`` (``roots``: arb balls, or None for
    ``t = infinity``, i.e. ``theta1 = 180`` degrees, handled in the chart ``1/t``).

    Where the leading coefficient of ``F1(., t_i)`` in ``a`` cannot be shown nonzero (a root
    ``alpha = 180`` degrees), the roots are taken in the chart ``1/a``: the resultant with formal
    degrees is the same up to sign, so the argument of the module docstring holds there."""
    out = Backsub()
    m, n = degree(F1, "a"), degree(E1, "a")
    tables = lazy_slice_tables(F1, E1, h, rho1)
    for i, t in enumerate(roots):
        F_tab, E_tab = tables(t is None)
        tv = flint.arb(0) if t is None else t
        found = candidates_at(F_tab, E_tab, i, tv, m, n, digits)
        if found is not None:
            zero = [c for c in found if c.verdict == "?"]
            if len(zero) != 1:
                raise CertificationError(
                    f"root {i} of Q: {len(zero)} roots of F1 have an E1 enclosure containing 0 "
                    f"at {digits} digits; raise precision_digits")
            zero[0].verdict = "couple" if zero[0].real else "common root not real"
            out.candidates.extend(found)
            continue
        out.candidates.append(subresultant_couple(F_tab, E_tab, i, tv, m, n))
    return out


def slice_tables(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, h: flint.arb, rho1: flint.arb,
                 at_infinity: bool = False) -> tuple[BivariateBalls, BivariateBalls]:
    """Ball tables of ``F1`` and ``E1`` in ``(a, t)`` for the slice, in the chart ``t`` or, at
    infinity, ``1/t`` (for ``theta1 = 180`` degrees)."""
    others = {"h": h, "r": rho1}
    return tuple(BivariateBalls(reverse_in(P, "t") if at_infinity else P, "a", "t", others)
                 for P in (F1, E1))


def lazy_slice_tables(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, h: flint.arb, rho1: flint.arb
                      ) -> Callable[[bool], tuple[BivariateBalls, BivariateBalls]]:
    """:func:`slice_tables` by chart (``at_infinity``), each built on first use only."""
    @lru_cache(maxsize=2)
    def tables(at_infinity: bool) -> tuple[BivariateBalls, BivariateBalls]:
        return slice_tables(F1, E1, h, rho1, at_infinity=at_infinity)
    return tables


def subresultant_couple(F_tab: BivariateBalls, E_tab: BivariateBalls, i: int, t,
                        m: int, n: int) -> Candidate:
    """The unique common root for a squareful ``F1(., t)``, from the first subresultant."""
    charted = choose_chart(F_tab.at(t), E_tab.at(t), m, n)
    if charted is None:
        raise CertificationError(f"root {i} of Q: F1(., t) loses its degree in every chart")
    f, g, chart = charted
    s11, s10 = first_subresultant(f, g)
    if s11.contains(0):
        raise CertificationError(
            f"root {i} of Q: at its theta1 two roots alpha of the singular curve's F1 lie too "
            "close to be separated, and the first subresultant of F1 and the cusp condition "
            "does not decide the common root either: the balls are too wide (near a design with "
            "congruent or similar base and platform, whole curves of the slice become singular "
            "and roots merge); raise precision_digits")
    z = flint.acb((-s10 / s11).real)  # real data: the unique common root is real
    return Candidate(i, z, True, g(z), "couple", technique="first subresultant",
                     chart=chart)


COLUMNS = ["root", "candidate", "real", "alpha_deg", "E1_contains_0", "verdict", "method",
           "chart", "a", "E1"]


def run(F1: str, E1: str, J: str, K: str, roots: str, geometry: Geometry, rho1: Fraction,
        digits: int, method: str, table: str, sidecar: str) -> dict:
    """The stage: for each root of ``Q``, the roots alpha of the route's test pair and the
    verdict of the cusp condition on each."""
    h2 = geometry.h2
    roots_path = roots
    f_name, g_name, note = test_pair(method, h2 == 0)
    derived = {"F1": F1, "E1": E1, "J": J, "K": K}
    ins = [derived[f_name], derived[g_name], roots_path]
    f, g = (read_poly(p, SLICE) for p in ins[:2])
    check_irreducible_curve(f, h2, rho1)
    with working_digits(digits):
        roots = read_roots(roots_path)
        res = backsubstitute(f, g, roots, h_ball(h2), arb_q(rho1), digits)
        rows = []
        per_root: dict[int, int] = {}
        for c in res.candidates:
            per_root[c.root] = per_root.get(c.root, 0) + 1
            rows.append({
                "root": c.root + 1, "candidate": per_root[c.root], "real": c.real,
                "alpha_deg": display(to_degrees(c.alpha)) if c.real else "",
                "E1_contains_0": bool(c.E1.contains(0)), "verdict": c.verdict,
                "method": c.technique, "chart": c.chart,
                "a": ball_text(c.a.real if c.real else c.a, digits + 5),
                "E1": ball_text(c.E1, 10)})
    write_table(table, rows, COLUMNS)
    summary = {"candidates": len(res.candidates), "couples": len(res.couples),
               "test": f"{f_name} = 0 and {g_name} = 0", "note": note}
    write_sidecar(sidecar, "backsub",
                  {"rho1": canonical_decimal(rho1), "method": method, "precision_digits": digits},
                  inputs=ins, outputs=[table], summary=summary)
    return summary

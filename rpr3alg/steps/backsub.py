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

When the balls cannot decide, whatever the precision, because the cusp condition does vanish at
two roots of ``F1(., t_i)`` (a common root that is no cusp, e.g. at a critical point of
``rho3^2`` where McAree's ``E1`` vanishes too, or two common roots at rational points), the root
is decided exactly (:func:`decide_exactly`): ``t_i`` is an algebraic number, a root of the
irreducible factor ``m`` of ``Q`` (or of its norm) that vanishes on its ball, and the gcd of
``F1`` and ``E1`` over the number field ``Q[t]/(m)`` has as roots exactly the common roots. A
candidate is a common root when that gcd, at ``t_i``, cannot be shown nonzero on it and as many
candidates remain as the gcd has roots. Each common root is a couple; step 7 then tells the
cusps from the others (``couples.csv`` says ``exact gcd`` in its column ``method``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from typing import Callable

import flint

from ..algebra.norms import rational_sqrt
from ..algebra.number_field import field_inverse, number_field_gcd
from ..algebra.resultants import first_subresultant
from ..core.artifacts import read_poly, write_sidecar, write_table
from ..core.balls import (BivariateBalls, arb_q, ball_text, chart_angle, choose_chart, display,
                          escalated, h_ball, is_real_root, to_degrees, working_digits)
from ..core.errors import ArtifactError, CertificationError, DegenerateError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import SLICE, degree, fmpq, reverse_in
from .resultant import ROUTES
from .roots import read_roots, real_roots_of_Q, split_in_h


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


@dataclass(frozen=True)
class ExactSlice:
    """The exact data of a slice that decide a root of ``Q`` exactly (:func:`decide_exactly`):
    ``Q(t, h)`` with ``h`` symbolic, ``h^2`` and ``rho1``."""

    Q: flint.fmpq_mpoly
    h2: Fraction
    rho1: Fraction


EXACT_GCD = "exact gcd"     # the column ``method`` of a root decided by decide_exactly
#: the largest degree of the field of t_i for the exact test: Euclid's algorithm over a field of
#: degree 48 (a generic root of Q at an irrational h) takes minutes, over one of degree 1 (a
#: rational theta1, where the cases met sit) milliseconds; beyond it, more digits decide
EXACT_FIELD_DEGREE = 8


def backsubstitute(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, roots: list,
                   h: flint.arb, rho1: flint.arb, digits: int,
                   exact: ExactSlice | None = None) -> Backsub:
    """Steps 5'-6' for every real root ``t_i`` of ``Q`` (``roots``: arb balls, or None for
    ``t = infinity``, i.e. ``theta1 = 180`` degrees, handled in the chart ``1/t``).

    Where the leading coefficient of ``F1(., t_i)`` in ``a`` cannot be shown nonzero (a root
    ``alpha = 180`` degrees), the roots are taken in the chart ``1/a``: the resultant with formal
    degrees is the same up to sign, so the argument of the module docstring holds there.
    ``exact``: the slice's exact data, to decide exactly a root the balls leave open
    (:func:`decide_exactly`); without it such a root raises :class:`CertificationError`."""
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
                if exact is None:
                    raise CertificationError(
                        f"root {i} of Q: {len(zero)} roots of F1 have an E1 enclosure "
                        f"containing 0 at {digits} digits; raise precision_digits")
                zero = decide_exactly(F1, E1, exact, i, t, found, m, n)
            for c in zero:
                c.verdict = "couple" if c.real else "common root not real"
            out.candidates.extend(found)
            continue
        try:
            out.candidates.append(subresultant_couple(F_tab, E_tab, i, tv, m, n))
        except CertificationError:
            if exact is None:
                raise
            out.candidates.extend(exact_couples(F1, E1, exact, i, t, F_tab, E_tab, m, n))
    return out


def root_field(x: ExactSlice, t: flint.arb | None) -> tuple[flint.fmpq_poly, flint.fmpq_poly]:
    """The number field of the root ``t`` of ``Q(., +h)`` (None: ``t = infinity``, the root 0
    of ``Q`` in the chart ``1/t``) as ``Q[t]/(m)``, and ``h`` in it: ``(m, h)``.

    ``m`` is the irreducible factor over ``Q`` of ``Q(t, h)`` (``h`` rational) or of its norm
    ``Qe^2 - h2 Qo^2`` that vanishes on the ball (distinct irreducible factors have no common
    root: exactly one does); for an irrational ``h``, ``h = -Qe/Qo`` in the field."""
    Q = reverse_in(x.Q, "t") if t is None else x.Q
    tv = flint.arb(0) if t is None else t
    e, o = split_in_h(Q, x.h2)
    hq = rational_sqrt(Fraction(x.h2))
    P = e + o * fmpq(hq) if hq is not None else e * e - fmpq(x.h2) * o * o
    _, factors = P.factor()
    vanishing = [f for f, _ in factors if _value(f, tv).contains(0)]
    if len(vanishing) != 1:
        raise CertificationError(
            f"the root theta1 = {_theta_text(t)} of Q is not told apart from the roots of the "
            f"other factors of Q at these digits ({len(vanishing)} factors vanish on its ball)")
    m = vanishing[0]
    if m.degree() > EXACT_FIELD_DEGREE:
        raise CertificationError(
            f"the root theta1 = {_theta_text(t)} of Q has degree {m.degree()} over Q, beyond "
            f"the exact test (degree {EXACT_FIELD_DEGREE} at most)")
    if hq is not None:
        return m, flint.fmpq_poly([fmpq(hq)])
    if (o % m).is_zero():
        raise CertificationError(
            f"the root theta1 = {_theta_text(t)} of Q is a root of Q at +h and -h: its field "
            "does not hold h, the exact test does not apply")
    return m, (-e * field_inverse(o % m, m)) % m


def _value(p: flint.fmpq_poly, x) -> flint.acb:
    """A rational polynomial at a ball."""
    return flint.acb_poly([flint.acb(arb_q(c)) for c in p.coeffs()])(flint.acb(x))


def _theta_text(t: flint.arb | None) -> str:
    return "180 deg" if t is None else f"{float(to_degrees(2 * t.atan()).mid()):.9g} deg"


def in_field(P: flint.fmpq_mpoly, x: ExactSlice, m: flint.fmpq_poly, hK: flint.fmpq_poly,
             at_infinity: bool) -> list[flint.fmpq_poly]:
    """``P(a, t, h, rho1)`` (chart ``1/t`` at infinity) as a polynomial in ``a`` over
    ``Q[t]/(m)``, with ``h = hK`` and ``rho1`` exact: its coefficients, lowest degree first."""
    if at_infinity:
        P = reverse_in(P, "t")
    ia, it, ih, ir = (SLICE.variable_to_index(v) for v in "athr")
    r = fmpq(x.rho1)
    parts: dict[tuple[int, int], dict[int, flint.fmpq]] = {}   # (a, h) -> {t: coefficient}
    for exps, c in P.terms():
        row = parts.setdefault((int(exps[ia]), int(exps[ih])), {})
        kt = int(exps[it])
        row[kt] = row.get(kt, 0) + c * r ** int(exps[ir])
    hpow = [flint.fmpq_poly([1])]
    out = [flint.fmpq_poly([]) for _ in range(degree(P, "a") + 1)]
    for (ka, kh), row in parts.items():
        while len(hpow) <= kh:
            hpow.append((hpow[-1] * hK) % m)
        ct = flint.fmpq_poly([row.get(k, 0) for k in range(max(row) + 1)]) % m
        out[ka] += ct * hpow[kh]
    return [p % m for p in out]


def in_chart(coeffs: list[flint.fmpq_poly], formal_degree: int, chart: str
             ) -> list[flint.fmpq_poly]:
    """Exact coefficients in the chart of :func:`rpr3alg.core.balls.choose_chart`: ``"a"``,
    ``"1/a"`` (reversed to the formal degree) or ``"a+90"`` (``(1-u)^n f((1+u)/(1-u))``)."""
    c = coeffs + [flint.fmpq_poly([])] * (formal_degree + 1 - len(coeffs))
    if chart == "a":
        return c
    if chart == "1/a":
        return list(reversed(c))
    plus, minus = flint.fmpq_poly([1, 1]), flint.fmpq_poly([1, -1])
    out = [flint.fmpq_poly([]) for _ in range(formal_degree + 1)]
    for k, ck in enumerate(c):
        for j, b in enumerate((plus ** k * minus ** (formal_degree - k)).coeffs()):
            out[j] += ck * b
    return out


def common_factor_at(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, x: ExactSlice,
                     t: flint.arb | None, chart: str, m_deg: int, n_deg: int
                     ) -> tuple[int, flint.acb_poly]:
    """The gcd of ``F1`` and ``E1`` (in ``a``, in the chart) over the field of the root ``t``
    of ``Q``: its degree (the number of common roots at ``t``, exactly) and the gcd at ``t``
    as a ball polynomial (its roots are the common roots)."""
    m, hK = root_field(x, t)
    F, E = (in_chart(in_field(P, x, m, hK, t is None), d, chart)
            for P, d in ((F1, m_deg), (E1, n_deg)))
    D = number_field_gcd(F, E, m)
    tv = flint.arb(0) if t is None else t
    return len(D) - 1, flint.acb_poly([_value(c, tv) for c in D])


def decide_exactly(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, x: ExactSlice, i: int,
                   t: flint.arb | None, found: list[Candidate], m: int, n: int
                   ) -> list[Candidate]:
    """The candidates at the root ``t_i`` that are common roots of ``F1`` and ``E1``, decided
    exactly where the balls left more (or fewer) than one open: the gcd ``D`` of degree ``k``
    over the field of ``t_i`` (:func:`common_factor_at`) has exactly the common roots as roots;
    the candidates (the roots of ``F1(., t_i)``, simple: they were isolated) where ``D``
    provably does not vanish are none, and when ``k`` remain, those are the ``k`` roots.
    Every candidate of the root gets the method ``exact gcd``."""
    deg, D = common_factor_at(F1, E1, x, t, found[0].chart, m, n)
    common = [c for c in found if D(c.a).contains(0)] if deg > 0 else []
    if len(common) != deg:
        raise CertificationError(
            f"root {i} of Q (theta1 = {_theta_text(t)}): F1 and the cusp condition have "
            f"{deg} common root(s) there (exact gcd over the field of theta1), but "
            f"{len(common)} roots of F1 are not told apart from them at these digits")
    for c in found:
        c.technique = EXACT_GCD
        if c.verdict == "?" and c not in common:
            c.verdict = "not a common root (exact gcd)"
    return common


def exact_couples(F1: flint.fmpq_mpoly, E1: flint.fmpq_mpoly, x: ExactSlice, i: int,
                  t: flint.arb | None, F_tab: BivariateBalls, E_tab: BivariateBalls,
                  m: int, n: int) -> list[Candidate]:
    """The common roots at ``t_i`` where ``F1(., t_i)`` is squareful and its first subresultant
    does not decide: the roots of the exact gcd (:func:`common_factor_at`) at ``t_i``."""
    tv = flint.arb(0) if t is None else t
    charted = choose_chart(F_tab.at(tv), E_tab.at(tv), m, n)
    if charted is None:
        raise CertificationError(f"root {i} of Q: F1(., t) loses its degree in every chart")
    _, g, chart = charted
    deg, D = common_factor_at(F1, E1, x, t, chart, m, n)
    if deg == 0:
        return []
    try:
        zs = D.roots(tol=flint.arb(10) ** (-flint.ctx.dps), maxprec=flint.ctx.prec * 4)
    except ValueError as exc:
        raise CertificationError(
            f"root {i} of Q (theta1 = {_theta_text(t)}): F1 and the cusp condition have a "
            f"multiple common root there (exact gcd of degree {deg}), not isolated") from exc
    out = []
    for z in zs:
        real = is_real_root(z, zs)
        z = flint.acb(z.real) if real else z
        out.append(Candidate(i, z, real, g(z), "couple" if real else "common root not real",
                             technique=EXACT_GCD, chart=chart))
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


def roots_at(Q: flint.fmpq_mpoly, h2: Fraction, digits: int, table: list, name: str
             ) -> list[flint.arb | None]:
    """The real roots of ``Q`` at ``digits``, computed again from ``Q`` for a precision beyond
    the one of the roots table ``table`` (:func:`rpr3alg.steps.roots.read_roots`, the file
    ``name``): the same roots in the same order, checked (each ball meets the table's)."""
    fresh = [r.t for r in real_roots_of_Q(Q, h2, digits)]
    same = len(fresh) == len(table) and all(
        (a is None) == (b is None) and (a is None or a.overlaps(b)) for a, b in zip(fresh, table))
    if not same:
        raise ArtifactError(f"{name}: its roots are not the real roots of Q (the input Q.poly); "
                            "delete it and rerun the roots stage")
    return fresh


def run(F1: str, E1: str, J: str, K: str, Q: str, roots: str, geometry: Geometry,
        rho1: Fraction, digits: int, method: str, table: str, sidecar: str) -> dict:
    """The stage: for each root of ``Q``, the roots alpha of the route's test pair and the
    verdict of the cusp condition on each; at ``digits`` or, where that does not decide, at the
    next precision of :func:`rpr3alg.core.balls.precision_ladder` (the roots of ``Q`` then
    computed again at that precision; the sidecar records the precision used). A root the
    balls cannot decide at any precision is decided exactly (:func:`decide_exactly`)."""
    h2 = geometry.h2
    roots_path, Q_path = roots, Q
    f_name, g_name, note = test_pair(method, h2 == 0)
    derived = {"F1": F1, "E1": E1, "J": J, "K": K}
    ins = [derived[f_name], derived[g_name], Q_path, roots_path]
    f, g, Qp = (read_poly(p, SLICE) for p in ins[:3])
    check_irreducible_curve(f, h2, rho1)
    exact = ExactSlice(Qp, h2, Fraction(rho1))

    def attempt(d: int) -> Backsub:
        with working_digits(d):
            listed = read_roots(roots_path)
            ts = listed if d == digits else roots_at(Qp, h2, d, listed, roots_path)
            return backsubstitute(f, g, ts, h_ball(h2), arb_q(rho1), d, exact)

    res, used, tried = escalated(attempt, digits, f"backsub of {geometry.name} at rho1 = "
                                 f"{canonical_decimal(Fraction(rho1))}")
    with working_digits(used):
        rows = []
        per_root: dict[int, int] = {}
        for c in res.candidates:
            per_root[c.root] = per_root.get(c.root, 0) + 1
            rows.append({
                "root": c.root + 1, "candidate": per_root[c.root], "real": c.real,
                "alpha_deg": display(to_degrees(c.alpha)) if c.real else "",
                "E1_contains_0": bool(c.E1.contains(0)), "verdict": c.verdict,
                "method": c.technique, "chart": c.chart,
                "a": ball_text(c.a.real if c.real else c.a, used + 5),
                "E1": ball_text(c.E1, 10)})
    write_table(table, rows, COLUMNS)
    summary = {"candidates": len(res.candidates), "couples": len(res.couples),
               "test": f"{f_name} = 0 and {g_name} = 0", "note": note,
               "decided_exactly": sorted({c.root + 1 for c in res.candidates
                                          if c.technique == EXACT_GCD}),
               "digits_used": used, "digits_tried": list(tried)}
    write_sidecar(sidecar, "backsub",
                  {"rho1": canonical_decimal(rho1), "method": method, "precision_digits": digits},
                  inputs=ins, outputs=[table], summary=summary)
    return summary

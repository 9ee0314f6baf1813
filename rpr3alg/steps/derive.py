"""Stage ``derive``: the paper's equations, derived with sympy from the constraint equations (1).

sympy does the calculus on small expressions: the constraint equations (1), the Jacobian
``dGamma/dtheta`` (5), the singularity equation (7) from the concurrency of the leg axes (6), the
adjugate (11)-(12) and the Hessians (14). Each small piece is then written in the slice
coordinates (``B1 = rho1 (cos theta1, sin theta1)``, ``B2``, ``B3`` from ``alpha``, with ``h``
symbolic, step 3) and turned into a polynomial of the tan-half parameters ``a = tan(alpha/2)``,
``t = tan(theta1/2)`` by python-flint, which also expands the large products of McAree's
condition (13). The results are ``F1`` (16) and ``E1`` (17) in ``Q[a, t, h, rho1]``.

Every trigonometric quantity is made polynomial through the leg vectors:
``rho_i cos(theta_i) = X_i``, ``rho_i sin(theta_i) = Y_i``.
"""
from __future__ import annotations

from functools import lru_cache

import flint
import sympy as sp

from ..core.artifacts import write_atomic, write_poly, write_sidecar
from ..core.geometry import Geometry, congruent_turn
from ..core.polys import (DK, KERNEL_TRIG_DEGREES, SLICE, degree, degrees, fmpq, normalize,
                          strip_factor)

# --- symbols of the paper -------------------------------------------------------------------
rho = sp.symbols("rho1:4", positive=True)
theta = sp.symbols("theta1:4", real=True)
A2x, A3x, A3y, d1, d2, d3 = sp.symbols("A2x A3x A3y d1 d2 d3", real=True)
# leg vectors L_i = B_i - A_i = rho_i (cos theta_i, sin theta_i)
X = sp.symbols("X1:4", real=True)
Y = sp.symbols("Y1:4", real=True)
# slice coordinates
c1, s1, ca, sa, h, r = sp.symbols("c1 s1 ca sa h r", real=True)
p_ = sp.Symbol("p", real=True)
GEOMETRY_SYMBOLS = {"A2x": A2x, "A3x": A3x, "A3y": A3y, "d1": d1, "d2": d2, "d3": d3}


def _b() -> list[sp.Matrix]:
    """Platform vertices from the leg coordinates, as in the paper's equation before (5)."""
    return [
        sp.Matrix([rho[0] * sp.cos(theta[0]), rho[0] * sp.sin(theta[0])]),
        sp.Matrix([A2x + rho[1] * sp.cos(theta[1]), rho[1] * sp.sin(theta[1])]),
        sp.Matrix([A3x + rho[2] * sp.cos(theta[2]), A3y + rho[2] * sp.sin(theta[2])]),
    ]


@lru_cache(maxsize=None)
def constraint_equations() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Equation (1): ``Gamma_i = |b_{i+1} - b_i|^2 - d_i^2``."""
    b1, b2, b3 = _b()
    return ((b2 - b1).dot(b2 - b1) - d1**2,
            (b3 - b2).dot(b3 - b2) - d2**2,
            (b1 - b3).dot(b1 - b3) - d3**2)


@lru_cache(maxsize=None)
def jacobian() -> sp.Matrix:
    """Equation (5): the constraint Jacobian ``dGamma/dtheta``."""
    return sp.Matrix(constraint_equations()).jacobian(sp.Matrix(theta))


@lru_cache(maxsize=None)
def hessians() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Equation (14): ``d^2 Gamma_i / dtheta^2``."""
    return tuple(sp.hessian(G, theta) for G in constraint_equations())


@lru_cache(maxsize=None)
def adjugate() -> sp.Matrix:
    """Equation (11): the adjugate of the Jacobian (its rows span the left kernel at a
    singularity, its columns the right kernel)."""
    return jacobian().adjugate()


@lru_cache(maxsize=None)
def singularity_equation() -> sp.Expr:
    """Equation (7) from (6): the three leg axes are concurrent (or parallel) iff the 3x3
    determinant of their line coefficients vanishes.

    Axis i is ``y cos(theta_i) - x sin(theta_i) - (A_iy cos(theta_i) - A_ix sin(theta_i)) = 0``.
    """
    base = [(0, 0), (A2x, 0), (A3x, A3y)]
    rows = []
    for (ax, ay), th in zip(base, theta):
        rows.append([-sp.sin(th), sp.cos(th), -(ay * sp.cos(th) - ax * sp.sin(th))])
    return sp.expand(sp.Matrix(rows).det())


@lru_cache(maxsize=None)
def mcaree_condition_symbolic() -> sp.Expr:
    """Equation (10)/(13) with ``u`` the first row and ``v`` the first column of (11), left
    unexpanded (it is expanded by python-flint)."""
    adj = adjugate()
    u = adj[0, :]
    v = adj[:, 0]
    H = hessians()
    M = u[0] * H[0] + u[1] * H[1] + u[2] * H[2]
    return (v.T * M * v)[0, 0]


def to_leg_coordinates(expr: sp.Expr) -> sp.Expr:
    """Rewrite ``rho_i cos(theta_i) -> X_i``, ``rho_i sin(theta_i) -> Y_i``.

    Raises ``ValueError`` if some ``rho_i`` is left over: every quantity derived from (1) by
    differentiating in ``theta`` is a polynomial in the leg vectors.
    """
    e = sp.expand(sp.expand_trig(expr))
    subs = {}
    for i in range(3):
        subs[sp.cos(theta[i])] = X[i] / rho[i]
        subs[sp.sin(theta[i])] = Y[i] / rho[i]
    e = sp.expand(e.xreplace(subs))
    if e.free_symbols & set(rho) or e.free_symbols & set(theta):
        raise ValueError(f"not a polynomial in the leg vectors: {e}")
    return e


def slice_substitution(g: Geometry | None = None) -> dict[sp.Symbol, sp.Expr]:
    """Leg vectors in the slice coordinates: ``B1 = r (c1, s1)``, ``B2 = B1 + d1 (ca, sa)``,
    ``B3 = B1 + R(alpha) (p, h)`` (the paper's (8)-(9) with ``d3 cos(beta) = p``,
    ``d3 sin(beta) = h``). With a geometry, its rationals replace the symbols; ``h`` and ``r``
    stay symbolic."""
    if g is None:
        a2x, a3x, a3y, dd1, pp = A2x, A3x, A3y, d1, p_
    else:
        a2x, a3x, a3y, dd1, pp = (sp.Rational(v.numerator, v.denominator)
                                  for v in (g.A2x, g.A3x, g.A3y, g.d1, g.p))
    b1 = (r * c1, r * s1)
    return {
        X[0]: b1[0], Y[0]: b1[1],
        X[1]: b1[0] + dd1 * ca - a2x, Y[1]: b1[1] + dd1 * sa,
        X[2]: b1[0] + pp * ca - h * sa - a3x, Y[2]: b1[1] + pp * sa + h * ca - a3y,
    }


def geometry_subs(g: Geometry) -> dict[sp.Symbol, sp.Rational]:
    """The geometry's rationals for its symbols, ``p`` included."""
    subs = {s: sp.Rational(getattr(g, k).numerator, getattr(g, k).denominator)
            for k, s in GEOMETRY_SYMBOLS.items()}
    subs[p_] = sp.Rational(g.p.numerator, g.p.denominator)
    return subs


def to_flint(expr: sp.Expr, gens: tuple, ctx: flint.fmpq_mpoly_ctx) -> flint.fmpq_mpoly:
    """A sympy polynomial in ``gens`` as a polynomial of the flint ring ``ctx``."""
    poly = sp.Poly(expr, *gens, domain="QQ")
    d = {}
    for exps, c in poly.terms():
        q = sp.Rational(c)
        d[exps] = flint.fmpq(int(q.p), int(q.q))
    return ctx.from_dict(d)


# --- small pieces as flint polynomials, geometry symbolic, cached ------------------------------

# Ring of the pieces: slice coordinates, then the geometry (substituted per geometry by flint).
PIECES = flint.fmpq_mpoly_ctx.get(("c1", "s1", "ca", "sa", "h", "r", "A2x", "A3x", "A3y", "d1",
                                   "p"), "lex")
_PIECE_GENS = (c1, s1, ca, sa, h, r, A2x, A3x, A3y, d1, p_)


def to_pieces(expr: sp.Expr) -> flint.fmpq_mpoly:
    """A sympy polynomial of the slice coordinates and the geometry as a flint polynomial."""
    return to_flint(sp.expand(expr), _PIECE_GENS, PIECES)


def geometry_values(g: Geometry) -> dict[str, flint.fmpq]:
    """The geometry as values of the geometry variables of :data:`PIECES`."""
    vals = {k: fmpq(getattr(g, k)) for k in ("A2x", "A3x", "A3y", "d1")}
    vals["p"] = fmpq(g.p)
    return vals


@lru_cache(maxsize=None)
def _leg_piece(kind: str, k: int = 0, i: int = 0, j: int = 0) -> flint.fmpq_mpoly:
    """A small piece of the derivation in slice coordinates, geometry symbolic: ``F1`` (the
    singularity equation (7) times rho1 rho2 rho3), ``J`` (an entry of (5)) or ``H`` (an entry of
    a Hessian (14))."""
    if kind == "F1":
        leg = to_leg_coordinates(singularity_equation() * rho[0] * rho[1] * rho[2])
    elif kind == "J":
        leg = to_leg_coordinates(jacobian()[i, j])
    else:
        leg = to_leg_coordinates(hessians()[k][i, j])
    return to_pieces(leg.xreplace(slice_substitution(None)))


def _piece(kind: str, g: Geometry, k: int = 0, i: int = 0, j: int = 0) -> flint.fmpq_mpoly:
    return _leg_piece(kind, k, i, j).subs(geometry_values(g))


# --- tan-half substitution, in python-flint ----------------------------------------------------

@lru_cache(maxsize=None)
def _half_angle_powers(var: str, n: int, ring: flint.fmpq_mpoly_ctx = SLICE):
    """Powers of ``1 - u^2``, ``2u`` and ``1 + u^2`` for ``cos = (1-u^2)/(1+u^2)``,
    ``sin = 2u/(1+u^2)`` (``u`` the variable ``var`` of ``ring``)."""
    u = ring.gens()[ring.variable_to_index(var)]
    C, S, W = [ring.constant(1)], [ring.constant(1)], [ring.constant(1)]
    for _ in range(n):
        C.append(C[-1] * (1 - u**2))
        S.append(S[-1] * (2 * u))
        W.append(W[-1] * (1 + u**2))
    return C, S, W


def tan_half(expr: sp.Expr | flint.fmpq_mpoly, n_theta: int, n_alpha: int) -> flint.fmpq_mpoly:
    """Numerator of ``expr(c1, s1, ca, sa, h, r)`` (geometry substituted) after the tan-half
    substitution, with the denominators ``(1+t^2)^n_theta (1+a^2)^n_alpha`` cleared.

    Using the same ``(n_theta, n_alpha)`` for every piece of a product keeps the denominators
    of all its terms equal, so products of numerators are numerators of products.
    """
    p = expr if isinstance(expr, flint.fmpq_mpoly) else to_pieces(expr)
    Ct, St, Wt = _half_angle_powers("t", n_theta)
    Ca, Sa, Wa = _half_angle_powers("a", n_alpha)
    hh, rr = SLICE.gens()[2], SLICE.gens()[3]
    out = SLICE.constant(0)
    for exps, c in p.terms():
        i, j, k, l, m, n = (int(e) for e in exps[:6])
        if any(exps[6:]):
            raise ValueError("substitute the geometry before the tan-half substitution")
        if i + j > n_theta or k + l > n_alpha:
            raise ValueError(f"block degree ({i + j}, {k + l}) exceeds ({n_theta}, {n_alpha})")
        out += (c * Ct[i] * St[j] * Wt[n_theta - i - j]
                * Ca[k] * Sa[l] * Wa[n_alpha - k - l] * hh**m * rr**n)
    return out


def strip_half_angle(p: flint.fmpq_mpoly) -> tuple[flint.fmpq_mpoly, dict[str, int]]:
    """Remove the factors ``1 + a^2`` and ``1 + t^2`` (no real zeros), the monomial factors
    ``rho1^k`` (the slice ``rho1 = 0`` is no slice) and ``h^k`` (a nonzero constant, except for a
    flat platform, where the polynomial without them is the limit ``h -> 0``), and normalise."""
    a, t, hh, rr = SLICE.gens()
    p, ka = strip_factor(p, 1 + a**2)
    p, kt = strip_factor(p, 1 + t**2)
    p, kh = strip_factor(p, hh)
    p, kr = strip_factor(p, rr)
    return normalize(p), {"1+a^2": ka, "1+t^2": kt, "h": kh, "rho1": kr}


def strip_rho1(p: flint.fmpq_mpoly) -> tuple[flint.fmpq_mpoly, dict[str, int]]:
    """Remove the factors ``rho1^k`` only (the slice ``rho1 = 0`` is no slice), keeping the
    formal degrees in ``a`` and ``t`` and any factor ``h`` (a kernel condition vanishing for a
    flat platform must stay visibly zero there); normalise."""
    p, kr = strip_factor(p, SLICE.gens()[3])
    return normalize(p), {"rho1": kr}


# --- the derived polynomials ------------------------------------------------------------------

class Derived:
    """The polynomials of one geometry, ``h`` and ``rho1`` (``r``) symbolic.

    ``E1`` (McAree's condition, the costliest expansion of the derivation, and in a fresh
    process the sympy derivation of its Hessians too) is made on first use: the sweeps, the
    critical values and the studies use the kernel route (``J``, ``K``, ``K2``) and reach
    ``E1`` only where a slice falls back to the paper route."""

    def __init__(self, g: Geometry, F1: flint.fmpq_mpoly, stripped_F1: dict[str, int],
                 kernel: dict[str, tuple[flint.fmpq_mpoly, dict[str, int]]],
                 DK: flint.fmpq_mpoly, degenerate: str = ""):
        self.g = g
        self.F1 = F1              # (16): singularity equation (7) times rho1 rho2 rho3
        self.J = kernel["J"][0]   # kernel route: det of d(rho2^2, rho3^2)/d(theta1, alpha)
        self.K = kernel["K"][0]   # kernel route: the kernel vector tangent to the singular curve
        self.K2 = kernel["K2"][0]  # the same with the second row (rho3^2): completeness of Q
        self.DK = DK              # direct kinematics sextic in tan(alpha/2)
        self._stripped = {"F1": stripped_F1, **{n: s for n, (_p, s) in kernel.items()}}
        self._E1: tuple[flint.fmpq_mpoly, dict[str, int]] | None = None
        # why the polynomials were reduced (:func:`degenerate_design`), or ""
        self.degenerate = degenerate

    @property
    def E1(self) -> flint.fmpq_mpoly:
        """(17): McAree's condition (13), expanded on first use."""
        if self._E1 is None:
            E1, sE = cusp_condition(self.g)
            if self.degenerate:         # the singular lines removed, as from the others
                E1, k = _reduced_curve(self.g, E1)
                sE = {**sE, "line alpha = 0": k}
            self._E1 = (E1, sE)
        return self._E1[0]

    @property
    def stripped(self) -> dict[str, dict[str, int]]:
        """The factors stripped from each polynomial (``E1``'s made if not yet)."""
        self.E1
        s = self._stripped
        return {"F1": s["F1"], "E1": self._E1[1], "J": s["J"], "K": s["K"], "K2": s["K2"]}


def singular_curve(g: Geometry) -> tuple[flint.fmpq_mpoly, dict[str, int]]:
    """``F1(a, t, h, rho1)`` (16): (7) times ``rho1 rho2 rho3`` in the slice coordinates."""
    return strip_half_angle(tan_half(_piece("F1", g), 3, 3))


def _cofactor_adjugate(m: list[list[flint.fmpq_mpoly]]) -> list[list[flint.fmpq_mpoly]]:
    """adj(M)[i][j] = (-1)^(i+j) minor(M)[j][i] for a 3x3 matrix of polynomials."""
    def minor(i, j):
        rows = [k for k in range(3) if k != i]
        cols = [k for k in range(3) if k != j]
        return (m[rows[0]][cols[0]] * m[rows[1]][cols[1]]
                - m[rows[0]][cols[1]] * m[rows[1]][cols[0]])
    return [[(-1) ** (i + j) * minor(j, i) for j in range(3)] for i in range(3)]


def slice_jacobian(g: Geometry) -> list[list[flint.fmpq_mpoly]]:
    """Numerators of the entries of (5) in the slice, all over ``(1+t^2)^2 (1+a^2)^2``."""
    return [[tan_half(_piece("J", g, 0, i, j), 2, 2) for j in range(3)] for i in range(3)]


def cusp_condition(g: Geometry) -> tuple[flint.fmpq_mpoly, dict[str, int]]:
    """``E1(a, t, h, rho1)`` (17): McAree's condition (13), ``v^T (sum u_i H_i) v`` with ``u``
    the first row and ``v`` the first column of the adjugate (11)."""
    Jn = slice_jacobian(g)
    adj = _cofactor_adjugate(Jn)
    u = adj[0]
    v = [adj[i][0] for i in range(3)]
    Hn = [[[tan_half(_piece("H", g, k, i, j), 2, 2) for j in range(3)] for i in range(3)]
          for k in range(3)]
    M = [[u[0] * Hn[0][i][j] + u[1] * Hn[1][i][j] + u[2] * Hn[2][i][j] for j in range(3)]
         for i in range(3)]
    Mv = [M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2] for i in range(3)]
    E = v[0] * Mv[0] + v[1] * Mv[1] + v[2] * Mv[2]
    return strip_half_angle(E)


def jacobian_determinant(g: Geometry) -> flint.fmpq_mpoly:
    """Numerator of ``det(dGamma/dtheta)`` in the slice (before stripping), for checks."""
    Jn = slice_jacobian(g)
    adj = _cofactor_adjugate(Jn)
    return Jn[0][0] * adj[0][0] + Jn[0][1] * adj[1][0] + Jn[0][2] * adj[2][0]


def _d_theta1(e: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    """d/dtheta1 of a polynomial in (c1, s1, ...): ``-s1 d/dc1 + c1 d/ds1``."""
    C1, S1 = PIECES.gens()[0], PIECES.gens()[1]
    return -S1 * e.derivative("c1") + C1 * e.derivative("s1")


def _d_alpha(e: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    CA, SA = PIECES.gens()[2], PIECES.gens()[3]
    return -SA * e.derivative("ca") + CA * e.derivative("sa")




@lru_cache(maxsize=None)
def _kernel_pieces() -> tuple[flint.fmpq_mpoly, flint.fmpq_mpoly, flint.fmpq_mpoly]:
    """``J``, ``K`` and ``K2`` of the kernel route in slice coordinates, geometry symbolic."""
    sub = slice_substitution(None)
    f2 = to_pieces(sub[X[1]] ** 2 + sub[Y[1]] ** 2)
    f3 = to_pieces(sub[X[2]] ** 2 + sub[Y[2]] ** 2)
    Jk = _d_theta1(f2) * _d_alpha(f3) - _d_alpha(f2) * _d_theta1(f3)
    Kk = _d_theta1(Jk) * _d_alpha(f2) - _d_alpha(Jk) * _d_theta1(f2)
    K2k = _d_theta1(Jk) * _d_alpha(f3) - _d_alpha(Jk) * _d_theta1(f3)
    return Jk, Kk, K2k


def kernel_condition(g: Geometry) -> dict[str, tuple[flint.fmpq_mpoly, dict[str, int]]]:
    """The kernel-tangency route: ``J = det d(f2, f3)/d(theta1, alpha)`` with ``f_i = rho_i^2``,
    and ``K = grad J . (df2/dalpha, -df2/dtheta1)``, the condition for the kernel of the map
    ``(theta1, alpha) -> (rho2^2, rho3^2)`` to be tangent to its singular curve (a cusp of a
    map between planes) wherever the first row of its Jacobian does not vanish; ``K2`` is the
    same condition with the second row, ``grad J . (df3/dalpha, -df3/dtheta1)``. Each with the
    factors stripped from it."""
    pieces = (p.subs(geometry_values(g)) for p in _kernel_pieces())
    return {name: strip_rho1(tan_half(p, KERNEL_TRIG_DEGREES[name],
                                      KERNEL_TRIG_DEGREES[name]))
            for name, p in zip(("J", "K", "K2"), pieces)}


@lru_cache(maxsize=None)
def direct_kinematics_symbolic() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The linear system for ``B1 = (x, y)`` from the differences of the three circle equations
    ``|B_i - A_i|^2 = R_i`` (``R_i = rho_i^2``), solved by Cramer's rule: returns ``(Dx, Dy, D)``
    with ``x = Dx / D``, ``y = Dy / D``, in ``ca, sa, h, R1, R2, R3`` and the geometry."""
    x, y = sp.symbols("x y", real=True)
    R1, R2, R3 = sp.symbols("R1 R2 R3", positive=True)
    B1 = sp.Matrix([x, y])
    B2 = B1 + d1 * sp.Matrix([ca, sa])
    B3 = B1 + sp.Matrix([p_ * ca - h * sa, p_ * sa + h * ca])
    A = [sp.Matrix([0, 0]), sp.Matrix([A2x, 0]), sp.Matrix([A3x, A3y])]
    circles = [(B - Ai).dot(B - Ai) - Ri for B, Ai, Ri in zip((B1, B2, B3), A, (R1, R2, R3))]
    lin = [sp.expand(circles[k] - circles[0]).subs(sa**2, 1 - ca**2) for k in (1, 2)]
    lin = [sp.expand(e) for e in lin]
    M = sp.Matrix([[sp.diff(e, x), sp.diff(e, y)] for e in lin])
    rhs = sp.Matrix([-(e.subs({x: 0, y: 0})) for e in lin])
    D = sp.expand(M.det())
    Dx = sp.expand(sp.Matrix.hstack(rhs, M[:, 1]).det())
    Dy = sp.expand(sp.Matrix.hstack(M[:, 0], rhs).det())
    return Dx, Dy, D


DK_PIECES = flint.fmpq_mpoly_ctx.get(("ca", "sa", "h", "R1", "R2", "R3", "A2x", "A3x", "A3y",
                                      "d1", "p"), "lex")


@lru_cache(maxsize=None)
def _sextic_piece() -> flint.fmpq_mpoly:
    """``Dx^2 + Dy^2 - R1 D^2`` in ``(ca, sa, h, R1, R2, R3)``, geometry symbolic."""
    Rs = sp.symbols("R1 R2 R3", positive=True)
    gens = (ca, sa, h, *Rs, A2x, A3x, A3y, d1, p_)
    Dx, Dy, D = (to_flint(e, gens, DK_PIECES) for e in direct_kinematics_symbolic())
    return Dx * Dx + Dy * Dy - DK_PIECES.gens()[3] * D * D


def degenerate_design(g: Geometry) -> str:
    """What makes ``g`` degenerate for the algorithm, and what :func:`derive` does about it
    (``""`` for a generic geometry).

    Directly congruent base and platform (:func:`congruent_turn`): at ``alpha = alpha0`` the
    legs are all parallel to ``B1`` and as long, so the whole line ``alpha = alpha0`` of every
    slice is singular and maps to the single joint point ``rho2 = rho3 = rho1``; the linear
    system for ``B1`` is singular there whatever the legs, and the direct-kinematics sextic has
    the spurious double root ``alpha0`` (``a^2``, or a drop of degree 2 at 180 degrees). The line
    ``alpha = alpha0 + 180`` (the platform the base turned half a turn: the legs meet at
    ``B1 / 2``) is singular all along too, but carries no cusp (tangency of the kernel to it
    needs ``B1`` parallel to both ``A2`` and ``A3``). ``h = |A3y|`` is rational.

    Such a design has no cusp: in complex notation ``B_k - A_k = B1 + w a_k`` with
    ``w = e^(i alpha) - 1`` (``a_k = A_k - A1``; ``-e^(i alpha) - 1`` for ``alpha0 = 180``), the two
    differences of the circle equations fix ``Z = conj(w) B1`` from ``rho_k^2 - rho1^2 -
    |w|^2 |a_k|^2``, and ``|B1|^2 = rho1^2`` reads ``|Z|^2 = rho1^2 |w|^2``: a quadratic in
    ``cos alpha``. The remaining quartic is even in ``a`` (modes in pairs ``+-alpha``, folds
    doubled: crossing the reduced curve changes the count by 4), and a triple root off
    ``alpha0`` would be a triple root of that quadratic."""
    turn = congruent_turn(g)
    if turn is None:
        return ""
    return (f"degenerate design: base and platform are congruent (the platform is the base "
            f"translated at alpha = {turn} deg). Whole lines of each slice are singular: alpha = "
            f"{turn} deg (mapped to the single joint point rho2 = rho3 = rho1, where the linear "
            f"system for B1 is singular whatever the legs) and alpha = {(turn + 180) % 360}"
            " deg (legs concurrent at B1/2, no cusp on it); both are removed from F1, J, E1, K "
            f"and K2 with h = {abs(g.A3y)} substituted, and the spurious double root alpha = "
            f"{turn} deg of the direct kinematics sextic is replaced by 1 + a^2 (no real root): "
            "the remaining quartic counts the other four assembly modes, and the cusps are its "
            "triple roots")


def _deflated_sextic(g: Geometry, sextic: flint.fmpq_mpoly, turn: int) -> flint.fmpq_mpoly:
    """The sextic of a congruent design with ``h`` set and its spurious double root at
    ``alpha0 = turn`` replaced by ``1 + a^2`` (degree 6 kept; the factor is exact)."""
    a = DK.gens()[0]
    P = sextic.subs({"h": fmpq(abs(g.A3y))})
    if turn == 0:
        P, k = strip_factor(P, a)
        if k != 2:
            raise ValueError(f"direct kinematics of a congruent design: expected a^2, found a^{k}")
    elif degree(P, "a") != 4:
        raise ValueError("direct kinematics of a congruent design: expected degree 4 at 180 deg")
    return normalize(P * (1 + a**2))


def _reduced_curve(g: Geometry, P: flint.fmpq_mpoly) -> tuple[flint.fmpq_mpoly, int]:
    """``P`` of a congruent design with ``h`` set and the factor ``a`` removed (the line
    ``alpha = 0``: ``alpha0`` or ``alpha0 + 180``, :func:`degenerate_design`)."""
    P, k = strip_factor(P.subs({"h": fmpq(abs(g.A3y))}), SLICE.gens()[0])
    return normalize(P), k


def direct_kinematics(g: Geometry) -> flint.fmpq_mpoly:
    """The direct kinematics polynomial of degree 6 in ``a = tan(alpha/2)``, in the ring
    ``Q[a, h, R1, R2, R3]``: ``Dx^2 + Dy^2 - R1 D^2`` after tan-half, ``(1+a^2)^3`` removed.

    Its real roots are the assembly modes for the squared leg lengths ``R1, R2, R3`` (a root at
    infinity, ``alpha = 180`` degrees, shows as a drop of degree)."""
    sextic = _sextic_piece().subs(geometry_values(g))
    n = max(int(e[0] + e[1]) for e, _c in sextic.terms())
    a = DK.gens()[0]
    C, S, W = _half_angle_powers("a", n, DK)
    hh, Rs = DK.gens()[1], DK.gens()[2:]
    out = DK.constant(0)
    for exps, c in sextic.terms():
        i, j, m, e1, e2, e3 = (int(e) for e in exps[:6])
        out += c * C[i] * S[j] * W[n - i - j] * hh**m * Rs[0]**e1 * Rs[1]**e2 * Rs[2]**e3
    out, k = strip_factor(out, 1 + a**2)
    # The sextic has harmonics up to 3 only (the degree-2 harmonic of D cancels), so the
    # degree-12 numerator carries exactly (1+a^2)^(n-3).
    if k < n - 3:
        raise ValueError(f"direct kinematics: expected (1+a^2)^{n - 3}, found (1+a^2)^{k}")
    if k > n - 3:  # a factor 1+a^2 of the sextic itself (non-generic): keep degree 6
        out = out * (1 + a**2) ** (k - (n - 3))
    turn = congruent_turn(g)
    if turn is not None:
        return _deflated_sextic(g, normalize(out), turn)
    return normalize(out)


def clear_caches() -> None:
    """Forget the cached symbolic derivation (for honest timings)."""
    for fn in (constraint_equations, jacobian, hessians, adjugate, singularity_equation,
               mcaree_condition_symbolic, direct_kinematics_symbolic, _half_angle_powers,
               _leg_piece, _kernel_pieces, _sextic_piece):
        fn.cache_clear()


def derive(g: Geometry) -> Derived:
    """All polynomials of geometry ``g`` (``h`` and ``rho1`` symbolic; ``E1`` on first use)."""
    F1, sF = singular_curve(g)
    kernel = kernel_condition(g)
    note = degenerate_design(g)
    if note:
        F1, k = _reduced_curve(g, F1)
        sF = {**sF, "line alpha = 0": k}
        kernel = {n: (lambda rk: (rk[0], {**sk, "line alpha = 0": rk[1]}))(_reduced_curve(g, p))
                  for n, (p, sk) in kernel.items()}
    return Derived(g, F1, sF, kernel, direct_kinematics(g), note)


@lru_cache(maxsize=32)
def derived(g: Geometry) -> Derived:
    """:func:`derive`, cached per geometry (the in-memory pipeline, the sweeps and the studies
    share it)."""
    return derive(g)


# --- the stage ----------------------------------------------------------------------------------

DESCRIPTIONS = {
    "F1": "(16): the singularity equation (7) times rho1 rho2 rho3, tan-half in alpha and theta1",
    "E1": "(17): McAree's cusp condition (13), u = first row, v = first column of (11)",
    "J": "kernel route: det d(rho2^2, rho3^2)/d(theta1, alpha) (the singular curve)",
    "K": "kernel route: grad J . (d rho2^2/d alpha, -d rho2^2/d theta1) (kernel tangent to J = 0)",
    "K2": "second row: grad J . (d rho3^2/d alpha, -d rho3^2/d theta1) (completeness of Q)",
    "DK": "direct kinematics: degree-6 polynomial in tan(alpha/2) for squared leg lengths R1..R3",
}


def equations_text(g: Geometry) -> str:
    """The symbolic derivation, printed (a person's view of where F1 and E1 come from)."""
    G = constraint_equations()
    Jm = jacobian()
    H = hessians()
    adj = adjugate()
    lines = [f"# Symbolic derivation for geometry {g.name}: "
             + ", ".join(f"{k} = {v}" for k, v in g.as_text().items()),
             f"# p = {g.p}, h^2 = {g.h2} (h kept symbolic)", ""]
    lines.append("## (1) constraint equations")
    lines += [f"Gamma{i + 1} = {sp.sstr(G[i])}" for i in range(3)]
    lines.append("\n## (5) Jacobian dGamma/dtheta, in leg coordinates X_i = rho_i cos theta_i, "
                 "Y_i = rho_i sin theta_i")
    for i in range(3):
        for j in range(3):
            lines.append(f"J[{i + 1},{j + 1}] = {sp.sstr(sp.factor(to_leg_coordinates(Jm[i, j])))}")
    lines.append("\n## (7) singularity equation (concurrent leg axes (6))")
    lines.append(f"{sp.sstr(sp.simplify(singularity_equation()))} = 0")
    lines.append("rho1 rho2 rho3 (7) = "
                 + sp.sstr(to_leg_coordinates(singularity_equation() * rho[0] * rho[1] * rho[2])))
    lines.append("\n## (11)-(12) adjugate of the Jacobian, in leg coordinates")
    for i in range(3):
        for j in range(3):
            lines.append(f"adj[{i + 1},{j + 1}] = {sp.sstr(sp.factor(to_leg_coordinates(adj[i, j])))}")
    lines.append("\n## (14) Hessians d^2 Gamma_k / dtheta^2, in leg coordinates")
    for k in range(3):
        for i in range(3):
            for j in range(i, 3):
                e = to_leg_coordinates(H[k][i, j])
                if e != 0:
                    lines.append(f"H{k + 1}[{i + 1},{j + 1}] = {sp.sstr(sp.factor(e))}")
    lines.append("\n## (13) McAree's condition")
    lines.append("E = v^T (u1 H1 + u2 H2 + u3 H3) v, u = adj[1,:], v = adj[:,1]; expanded by "
                 "python-flint after the slice substitution below")
    lines.append("\n## slice coordinates (8)-(9), step 3: c1 = cos theta1, s1 = sin theta1, "
                 "ca = cos alpha, sa = sin alpha, r = rho1")
    for k, v in slice_substitution(g).items():
        lines.append(f"{k} = {sp.sstr(v)}")
    return "\n".join(lines) + "\n"


def run(geometry: Geometry, F1: str, E1: str, J: str, K: str, K2: str, DK: str, equations: str,
        sidecar: str) -> dict:
    """The stage: write ``F1``, ``E1``, ``J``, ``K``, ``K2``, ``DK``, the printed derivation and
    the sidecar."""
    g = geometry
    d = derive(g)
    paths = []
    for name, path in (("F1", F1), ("E1", E1), ("J", J), ("K", K), ("K2", K2), ("DK", DK)):
        write_poly(path, name, getattr(d, name), DESCRIPTIONS[name])
        paths.append(path)
    write_atomic(equations, equations_text(g))
    paths.append(equations)
    summary = {n: {"degrees": degrees(getattr(d, n)), "terms": len(getattr(d, n))}
               for n in ("F1", "E1", "J", "K", "K2", "DK")}
    summary["stripped_factors"] = d.stripped
    if d.degenerate:
        summary["degenerate"] = d.degenerate
    write_sidecar(sidecar, "derive", {"geometry": g.as_text(), "name": g.name,
                  "p": str(g.p), "h2": str(g.h2)}, outputs=paths, summary=summary)
    return summary

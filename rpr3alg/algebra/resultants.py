"""Resultants by evaluation and interpolation (the degree-96 resultant of step 4 and the
sweep's symbolic ones: the parameter chosen by cost, Newton's or Lagrange's form), and the
first subresultant of two ball polynomials (the common root of a couple, step 5')."""
from __future__ import annotations

import math
from functools import lru_cache

import flint


# --- resultants by interpolation ----------------------------------------------------------------

def newton_interpolation(points: list[int], values: list, x):
    """The polynomial of degree ``< len(points)`` taking ``values`` at the integer ``points``,
    as a polynomial in ``x`` (a generator of the values' ring): Newton's divided differences,
    then the Newton form expanded by Horner's rule. The reference for
    :func:`lagrange_interpolation`, which the resultants use."""
    coef = list(values)
    for j in range(1, len(points)):
        for i in range(len(points) - 1, j - 1, -1):
            coef[i] = (coef[i] - coef[i - 1]) * flint.fmpq(1, points[i] - points[i - j])
    out = coef[-1]
    for i in range(len(points) - 2, -1, -1):
        out = out * (x - points[i]) + coef[i]
    return out


@lru_cache(maxsize=64)
def _lagrange_basis(points: tuple[int, ...]) -> tuple[flint.fmpz_mat, list[int], int]:
    """For the integer ``points``: the matrix whose column ``i`` holds the coefficients of
    ``M(x) / (x - x_i)``, ``M = prod (x - x_j)``, and the weights ``1 / M'(x_i) = s_i / L``
    as integers ``s_i`` over one ``L``."""
    X = flint.fmpz_poly([0, 1])
    M = flint.fmpz_poly([1])
    for p in points:
        M *= X - p
    dM = M.derivative()
    n = len(points)
    columns = [(M / (X - p)).coeffs() for p in points]       # exact, degree n - 1
    weights = [int(dM(p)) for p in points]
    L = math.lcm(*weights)
    basis = flint.fmpz_mat(n, n, [columns[i][k] for k in range(n) for i in range(n)])
    return basis, [L // w for w in weights], L


def lagrange_interpolation(points: list[int], values: list, x):
    """The polynomial of degree ``< len(points)`` taking ``values`` (``fmpq_mpoly`` free of
    ``x``) at the distinct integer ``points``, as a polynomial in the generator ``x``: the same
    polynomial as :func:`newton_interpolation`, by Lagrange's formula as one integer matrix
    product ``coefficients = basis * diag(s) * values`` (flint's, in C: 2 times faster than
    the divided differences on the paper's slice resultant, 97 points).

    >>> a, x = flint.fmpq_mpoly_ctx.get(("a", "x"), "lex").gens()
    >>> values = [a, 2 * a + 1, a**0 / 2]
    >>> lagrange_interpolation([0, 1, -1], values, x)
    a*x + a + 3/4*x^2 + 1/4*x
    >>> _ == newton_interpolation([0, 1, -1], values, x)
    True
    """
    ctx = x.context()
    monoms = [v.monoms() for v in values]
    coeffs = [v.coeffs() for v in values]
    index: dict = {}
    for ms in monoms:
        for e in ms:
            if e not in index:
                index[e] = len(index)
    if not index:
        return ctx.from_dict({})                            # every value 0
    den = flint.fmpz(1)
    for cs in coeffs:
        for c in cs:
            if c.q != 1:
                den = den.lcm(c.q)
    basis, scale, L = _lagrange_basis(tuple(points))
    n, m = len(points), len(index)
    entries = [0] * (n * m)
    for i, (ms, cs) in enumerate(zip(monoms, coeffs)):
        base, s = i * m, scale[i]
        for e, c in zip(ms, cs):
            entries[base + index[e]] = c.p * s if den == 1 else c.p * (den // c.q) * s
    C = (basis * flint.fmpz_mat(n, m, entries)).entries()     # row k: coefficients of x^k
    order = list(index)                                     # the monomials, free of x
    out = ctx.from_dict({})
    for k in range(n):
        row = C[k * m:(k + 1) * m]
        out += ctx.from_dict({e: c for e, c in zip(order, row) if c}) * x ** k
    return out / (den * L)


def resultant_interpolated(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly,
                           param: str | tuple[str, ...] = "h", var: str = "a") -> flint.fmpq_mpoly:
    """``Res_var(f, g)`` by evaluation at integer values of ``param`` and interpolation.

    The Sylvester determinant bounds the degree in ``param``:
    ``deg_var(f) deg_p(g) + deg_var(g) deg_p(f)``. At each of that many plus one points where
    the leading coefficients in ``var`` do not vanish identically (so the specialised resultant
    is the specialisation of the resultant), a resultant with one variable fewer is taken;
    interpolation (:func:`lagrange_interpolation`) then gives the exact result, identical to
    ``f.resultant(g, var)``.
    A tuple of parameters nests the evaluations (the first outermost): each point's resultant
    is itself interpolated in the next one, down to a resultant in fewer variables (with
    ``rho1`` and ``h`` both evaluated, a kernel resultant is 4 times faster than with ``rho1``
    alone; evaluating ``t`` as well is slower, the Newton forms then dominate).

    >>> a, t, h, r = flint.fmpq_mpoly_ctx.get(("a", "t", "h", "r"), "lex").gens()
    >>> f, g = a**2 * r + t * h - 1, a * h + r * t
    >>> resultant_interpolated(f, g, ("r", "h")) == f.resultant(g, "a")
    True
    """
    params = (param,) if isinstance(param, str) else tuple(param)
    if not params:
        return f.resultant(g, var)
    ctx = f.context()
    iv = ctx.variable_to_index(var)
    ip = ctx.variable_to_index(params[0])
    m, n = f.degrees()[iv], g.degrees()[iv]
    bound = _degree_bound(f, g, var, params[0])
    points, values = [], []
    k = 0
    while len(points) <= bound:
        # 0, 1, -1, 2, -2, ...: small points keep the numbers small
        x = (k + 1) // 2 * (1 if k % 2 else -1)
        k += 1
        fx, gx = f.subs({params[0]: flint.fmpq(x)}), g.subs({params[0]: flint.fmpq(x)})
        if fx.degrees()[iv] != m or gx.degrees()[iv] != n:
            continue
        points.append(x)
        values.append(resultant_interpolated(fx, gx, params[1:], var))
    return lagrange_interpolation(points, values, ctx.gens()[ip])


#: the last few resultants of :func:`cached_resultant`: (f, g, param, var, result)
_RECENT: list[tuple] = []


def cached_resultant(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly,
                     param: str | tuple[str, ...] = "h", var: str = "a") -> flint.fmpq_mpoly:
    """:func:`resultant_interpolated`, remembered for the last few pairs (compared exactly):
    the sweep's ``Q`` and the range-completeness proof both need ``Res_a(J, K)``."""
    for rf, rg, rp, rv, R in _RECENT:
        if rp == param and rv == var and rf == f and rg == g:
            return R
    R = resultant_interpolated(f, g, param, var)
    _RECENT.insert(0, (f, g, param, var, R))
    del _RECENT[4:]            # two designs (J, K and J, K2 each): memory stays bounded
    return R


def cheapest_parameter(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly, params: tuple[str, ...],
                       var: str = "a") -> str:
    """The parameter of ``params`` in which :func:`resultant_interpolated` is cheapest to run:
    the fewest points times the square of the degree left in the other parameters (a point's
    bivariate resultant grows about so). For the paper's pair at a slice this is ``t``: 97
    points in ``(a, h)`` instead of 37 in ``(a, t)``, 2.6 times faster; the result is the
    same polynomial whichever is chosen.

    >>> a, t, h, r = flint.fmpq_mpoly_ctx.get(("a", "t", "h", "r"), "lex").gens()
    >>> cheapest_parameter(a**4 * t**4 + h, a**12 * t**12 * h**6 + 1, ("h", "t"))
    't'
    """
    points = {v: _degree_bound(f, g, var, v) + 1 for v in params}
    return min(params, key=lambda v: points[v] * math.prod(
        points[w] ** 2 for w in params if w != v))


def _degree_bound(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly, var: str, param: str) -> int:
    """The Sylvester bound on the degree of ``Res_var(f, g)`` in ``param``:
    ``deg_var(f) deg_param(g) + deg_var(g) deg_param(f)``."""
    ctx = f.context()
    iv, ip = ctx.variable_to_index(var), ctx.variable_to_index(param)
    return int(f.degrees()[iv] * g.degrees()[ip] + g.degrees()[iv] * f.degrees()[ip])


# --- ball polynomials -----------------------------------------------------------------------------

def first_subresultant(f: flint.acb_poly, g: flint.acb_poly) -> tuple[flint.acb, flint.acb]:
    """Coefficients ``(s11, s10)`` of the first subresultant of ``f`` and ``g`` (degrees ``m``,
    ``n``), from the determinants of the Sylvester submatrices."""
    m, n = f.degree(), g.degree()
    fc = list(reversed(f.coeffs()))  # leading coefficient first
    gc = list(reversed(g.coeffs()))
    width = m + n - 1
    rows = []
    for i in range(n - 1):
        rows.append([flint.acb(0)] * i + fc + [flint.acb(0)] * (width - i - m - 1))
    for i in range(m - 1):
        rows.append([flint.acb(0)] * i + gc + [flint.acb(0)] * (width - i - n - 1))
    size = m + n - 2

    def det_with(last_col: int) -> flint.acb:
        cols = list(range(size - 1)) + [last_col]
        return flint.acb_mat([[row[c] for c in cols] for row in rows]).det()

    return det_with(size - 1), det_with(size)

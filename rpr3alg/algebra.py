"""Generic exact algorithms the stages share: resultants by evaluation and interpolation, the
multi-modular discriminant of a polynomial over a quadratic field ``Q(h)``, ``h^2 = h2``
(residues modulo primes in which ``h2`` is a square, joined by the Chinese remainder theorem up
to a proven bound), the certified real roots of a norm, and the first subresultant of two ball
polynomials.
"""
from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache
from itertools import accumulate, repeat

import flint

from .core.balls import arb_q
from .core.errors import CertificationError

#: A cap on the primes of :func:`discriminant_parts` (about 124k bits; 206 suffice for the
#: paper's manipulator).
MAX_PRIMES = 2000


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


# --- the multi-modular discriminant ---------------------------------------------------------------

def prev_prime(n: int) -> int:
    """The largest prime below ``n``."""
    n -= 1
    while not flint.fmpz(n).is_prime():
        n -= 1
    return n


def primes_with_sqrt(h2: Fraction, start: int = 1 << 62):
    """Primes ``p = 3 mod 4`` below ``start`` in which ``h2`` is a nonzero square (or ``h2``
    is 0), downwards, with ``s = sqrt(h2) mod p``."""
    p = start
    while True:
        p = prev_prime(p)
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


def crt_into(acc: dict, mod_vals: dict, M: int, p: int) -> None:
    """Update the symmetric CRT residues ``acc`` (modulo ``M``) with values modulo ``p``."""
    inv = pow(M % p, -1, p)
    newM = M * p
    for k in set(acc) | set(mod_vals):
        old = acc.get(k, 0)
        x = old + M * (((mod_vals.get(k, 0) - old) * inv) % p)
        if x > newM // 2:
            x -= newM
        acc[k] = x


def _l1_by_degree(e: dict, o: dict) -> list[int]:
    """The l1 norms of the coefficients of ``P = e + h o`` in ``t`` (dicts over ``(t, x)``):
    bounds of their moduli on the unit torus ``|h| = |x| = 1``."""
    n = max(k[0] for k in list(e) + list(o))
    l1 = [0] * (n + 1)
    for part in (e, o):
        for (kt, _), c in part.items():
            l1[kt] += abs(c)
    return l1


def resultant_bound(e: dict, o: dict) -> int:
    """A bound on the coefficients of ``R(h, x) = Res_t(P, dP/dt)``, ``P = e + h o`` (dicts
    over the exponents ``(t, x)``, as :func:`split_in_root` gives them).

    Hadamard's inequality on the Sylvester matrix at any point of the unit torus
    ``|h| = |x| = 1``, where an entry ``c_k(h, x)`` is at most its l1 norm, bounds ``|R|``
    there; by Cauchy's estimate every coefficient of ``R`` is at most that maximum."""
    l1 = _l1_by_degree(e, o)
    n = len(l1) - 1
    rows_p = sum(x * x for x in l1)                            # n - 1 rows of P
    rows_dp = sum((k * x) ** 2 for k, x in enumerate(l1))       # n rows of P'
    return math.isqrt(rows_p ** (n - 1) * rows_dp ** n) + 1


def quotient_bound(e: dict, o: dict) -> int:
    """A bound on the coefficients of ``Res_t(P, dP/dt) / lc_t(P)`` (the discriminant up to
    sign), ``P = e + h o`` as in :func:`resultant_bound`.

    In the Sylvester matrix, subtracting ``n`` times the first row from the first row of ``P'``
    leaves ``lc`` alone in the first column (the row becomes ``-(n - j) a_j``), so the
    quotient is the determinant of the minor of order ``2 n - 2``: ``n - 2`` rows of ``P``,
    that row, and ``n - 1`` rows of ``P'``; Hadamard and Cauchy as there."""
    l1 = _l1_by_degree(e, o)
    n = len(l1) - 1
    rows_p = sum(x * x for x in l1)
    rows_dp = sum((k * x) ** 2 for k, x in enumerate(l1))
    row_mod = sum(((n - k) * x) ** 2 for k, x in enumerate(l1))
    return math.isqrt(rows_p ** (n - 2) * row_mod * rows_dp ** (n - 1)) + 1


def primes_with_sqrt_and_roots(h2: Fraction, order: int, start: int = 1 << 62):
    """Primes ``p = 1 mod order`` below ``start`` in which ``h2`` is a nonzero square (or
    ``h2`` is 0), downwards, with ``s = sqrt(h2) mod p`` and a primitive ``order``-th root of
    unity ``w`` mod ``p``: the points of an evaluation whose interpolation is an inverse
    discrete Fourier transform.

    >>> p, s, w = next(primes_with_sqrt_and_roots(Fraction(2), 462))
    >>> p % 462, s * s % p, pow(w, 462, p), [pow(w, 462 // q, p) != 1 for q in (2, 3, 7, 11)]
    (1, 2, 1, [True, True, True, True])
    """
    factors = [int(q) for q, _ in flint.fmpz(order).factor()]
    p = (start - 2) // order * order + 1
    while p > order:
        p -= order
        if not flint.fmpz(p).is_prime() or h2.denominator % p == 0:
            continue
        if h2 == 0:
            s = 0
        else:
            if h2.numerator % p == 0:
                continue
            x = h2.numerator % p * pow(h2.denominator % p, -1, p) % p
            if pow(x, (p - 1) // 2, p) != 1:
                continue
            s = int(flint.nmod(x, p).sqrt())
        # w = a^((p-1)/order) has order exactly ``order`` when no w^(order/q) is 1 (for a
        # power of two: a is the first non-residue)
        a = 2
        while True:
            w = pow(a, (p - 1) // order, p)
            if all(pow(w, order // q, p) != 1 for q in factors):
                break
            a += 1
        yield p, s, w


def _discriminant_setting(P: flint.fmpq_mpoly, h2: Fraction, var: str, param: str,
                          quotient: bool = False):
    """What the routes to the discriminant start from: ``c P = e + h o`` (integer dicts
    over the exponents of ``(var, param)`` with no common factor), the degree ``n_t`` in
    ``var``, ``K`` (the power of ``den h2`` that makes ``A`` and ``B`` integral) and the proven
    bound on their coefficients (see :func:`discriminant_parts_bivariate`); with ``quotient``,
    those of ``Res_t(P, dP/dt) / lc_t(P)`` (degree ``2 n_t - 2`` in the coefficients, the
    bound of :func:`quotient_bound`).

    The content is divided out because the resultant is homogeneous of degree ``2 n_t - 1`` in
    the coefficients: it divides the resultant's coefficients, and the bound, by
    ``content^(2 n_t - 1)`` (2^8 71^8 for the paper's ``Q``: 2726 bits, 44 primes fewer)."""
    e, o = split_in_root(P, h2, (var, param))
    content = math.gcd(*e.values(), *o.values())
    if content > 1:
        e = {k: v // content for k, v in e.items()}
        o = {k: v // content for k, v in o.items()}
    n_t = max(k[0] for k in list(e) + list(o))
    K = (2 * n_t - (2 if quotient else 1)) // 2
    num, den = h2.numerator, h2.denominator
    H = quotient_bound(e, o) if quotient else resultant_bound(e, o)
    bound = H * sum(num ** k * den ** (K - k) for k in range(K + 1))
    return e, o, n_t, K, bound


def reversal_symmetric(e: dict, o: dict, n_t: int) -> bool:
    """True when ``t^n P(-1/t, h, -x) = +-P(t, h, x)`` for ``P = e + h o`` of degree ``n`` in
    ``t`` (dicts over ``(t, x)``). The substitution ``t -> -1/t`` has determinant 1, so it keeps
    the discriminant in ``t``: ``Disc_t P`` is then even in ``x``. ``Q(t, h, rho1)`` has this
    symmetry (a turn of the platform by pi with ``rho1 -> -rho1``).

    >>> reversal_symmetric({(2, 0): 1, (1, 1): 3, (0, 0): 1}, {}, 2)   # disc 9 x^2 - 4
    True
    >>> reversal_symmetric({(2, 0): 1, (1, 1): 3, (0, 1): 1}, {}, 2)   # disc 9 x^2 - 4 x
    False
    """
    for sign in (1, -1):
        if all(part.get((n_t - kt, kx), 0) * (-1) ** (n_t - kt + kx) == sign * v
               for part in (e, o) for (kt, kx), v in part.items()):
            return True
    return False


def crt_symmetric(residues: list[dict], primes: list[int]) -> dict:
    """The integers ``x_k`` with ``|x_k| < M / 2`` and ``x_k = residues[i][k] mod primes[i]``
    (``M`` the product of the primes), every ``k`` at once: ``x = sum_i r_i e_i mod M`` with
    ``e_i = 1 mod p_i``, ``0`` modulo the other primes, as one integer matrix product.

    >>> crt_symmetric([{0: 2, 1: 6}, {0: 3, 1: 0}], [7, 5])
    {0: -12, 1: -15}
    """
    M = math.prod(primes)
    keys = sorted(set().union(*residues))
    basis = []
    for p in primes:
        rest = M // p
        basis.append(rest * pow(rest % p, -1, p))
    R = flint.fmpz_mat(len(keys), len(primes),
                       [res.get(k, 0) for k in keys for res in residues])
    X = R * flint.fmpz_mat(len(primes), 1, basis)
    out = {}
    for k, x in zip(keys, X.entries()):
        x = int(x) % M
        out[k] = x - M if x > M // 2 else x
    return out


def discriminant_parts(P: flint.fmpq_mpoly, h2: Fraction, var: str = "t", param: str = "r",
                       max_primes: int = MAX_PRIMES
                       ) -> tuple[flint.fmpz_poly, flint.fmpz_poly, int]:
    """``A, B`` in ``Z[x]`` with ``Res_t(P, dP/dt) = c (A(x) + h B(x))`` modulo ``h^2 = h2``,
    and the number of primes used: the same exact polynomials as
    :func:`discriminant_parts_bivariate` (same bound, same scaling), by univariate resultants.

    Modulo each prime ``p = 1 mod n`` (``n - 1`` the degree bound ``(2 deg_t P - 1)
    deg_x P`` of the resultant in ``x``) the coefficients of ``P`` in ``t`` are evaluated at
    the ``n``-th roots of unity (one matrix product), each specialisation's ``Res_t(P,
    dP/dt)`` is a univariate ``nmod_poly`` resultant of degree ``deg_t P`` (valid: the leading
    coefficient does not vanish at the point, else the prime is skipped), and the resultant's
    coefficients come back by an inverse discrete Fourier transform (Bluestein's, of any size:
    :class:`Chirp`). The Chinese remainder theorem (one integer matrix product) runs once the
    product of the primes exceeds twice the proven bound of
    :func:`discriminant_parts_bivariate`.
    """
    e, o, n_t, K, bound = _discriminant_setting(P, h2, var, param)
    return _discriminant_by_fourier(e, o, n_t, K, bound, h2, var, max_primes, False)


def discriminant_in_square(P: flint.fmpq_mpoly, h2: Fraction, var: str = "t",
                           param: str = "r", max_primes: int = MAX_PRIMES
                           ) -> tuple[flint.fmpz_poly, flint.fmpz_poly, int] | None:
    """For ``P`` with the symmetry of :func:`reversal_symmetric`: ``A, B`` in ``Z[y]`` with
    ``Res_t(P, dP/dt) = c lc_t(P) (A(x^2) + h B(x^2))`` modulo ``h^2 = h2`` (``c > 0``
    rational), and the number of primes; None without the symmetry.

    The quotient ``Res_t(P, dP/dt) / lc_t(P)`` is even in ``x``, so its half degree in
    ``y = x^2`` needs half the points of :func:`discriminant_parts`: the points ``c w^j``,
    ``j < n``, with ``w`` of order ``2 n``, are ``y = c^2 w^(2j)``, the ``n``-th roots of
    unity (times ``c^2``); each point's value is the univariate resultant divided by the
    leading coefficient there. The quotient's own Hadamard bound (:func:`quotient_bound`) is
    smaller than the resultant's. The roots of ``A + h B`` in ``y`` are a quarter of the work
    of those of the resultant: half the degree."""
    e, o, n_t, K, bound = _discriminant_setting(P, h2, var, param, quotient=True)
    if not reversal_symmetric(e, o, n_t):
        return None
    return _discriminant_by_fourier(e, o, n_t, K, bound, h2, var, max_primes, True)


def _discriminant_by_fourier(e: dict, o: dict, n_t: int, K: int, bound: int, h2: Fraction,
                             var: str, max_primes: int, in_square: bool
                             ) -> tuple[flint.fmpz_poly, flint.fmpz_poly, int]:
    """The multi-modular loop of :func:`discriminant_parts` (``in_square`` False: the
    resultant in ``x``) and :func:`discriminant_in_square` (True: the quotient in ``y = x^2``).
    """
    d_x = max(k[1] for k in list(e) + list(o))
    den = h2.denominator
    # as many points as the degree bound allows coefficients (Bluestein's transform takes any
    # size); in y = x^2 the points c w^j, j < size, with w of order 2 size
    size = ((n_t - 1) if in_square else (2 * n_t - 1)) * d_x + 1
    order = 2 * size if in_square else size
    res_a, res_b, primes = [], [], []
    M = 1
    for p, s, w in primes_with_sqrt_and_roots(h2, order):
        if M > 2 * bound:
            break
        if len(primes) >= max_primes:
            raise CertificationError(
                f"the discriminant of a polynomial of degree {n_t} in {var} needs more than "
                f"{max_primes} primes of 62 bits")
        # the points c w^j: a coset c != 1 where the leading coefficient vanishes at a root of
        # unity (it has at most deg_x P roots), or skip the prime
        for c in range(1, 9):
            parts = _residues_by_fourier(e, o, n_t, d_x, p, s, w, order, size, c, in_square)
            if parts is not None:
                break
        else:
            continue
        z, cz = (w * w % p, c * c % p) if in_square else (w, c)     # the points in y
        scale = pow(den, K, p)
        shift = list(accumulate(repeat(pow(cz, -1, p), size - 1), lambda a, b: a * b % p,
                                initial=1))               # c^-k: R(c x) back to R(x)
        # the inverse transform (points z^-k), the chirp's last factor and c^-k in one pass
        chirp = Chirp(pow(z, -1, p), size, p)
        post = [x * y % p for x, y in zip(chirp.down, shift)]
        factor_a = pow(size, -1, p) * pow(2, -1, p) * scale % p
        res_a.append({k: v * factor_a % p for k, v in
                      enumerate(chirp.transform(parts[0], post)) if v})
        if s:
            factor_b = pow(size, -1, p) * pow(2 * s, -1, p) * scale % p
            res_b.append({k: v * factor_b % p for k, v in
                          enumerate(chirp.transform(parts[1], post)) if v})
        else:
            res_b.append({})
        primes.append(p)
        M *= p
    return int_poly(crt_symmetric(res_a, primes)), int_poly(crt_symmetric(res_b, primes)), \
        len(primes)


class Chirp:
    """The discrete Fourier transform ``X_k = sum_j v_j W^(j k)`` (``k, j < n``) modulo a prime
    ``p``, ``W`` of order dividing ``n``, as one polynomial product (Bluestein's chirp, with
    ``j k = C(j + k, 2) - C(j, 2) - C(k, 2)`` so that no square root of ``W`` is needed):
    ``X_k = W^-C(k,2) sum_j (v_j W^-C(j,2)) W^C(j+k,2)``, a correlation. The same values as
    evaluating ``sum_j v_j y^j`` at the ``n`` points ``W^k`` (a subproduct tree: 30 times
    slower at ``n = 512``).

    >>> p, n = 97, 8                     # 8 divides 96: 33 has order 8 modulo 97
    >>> W = 33; v = [3, 1, 4, 1, 5, 9, 2, 6]
    >>> Chirp(W, n, p).transform(v) == [sum(x * pow(W, j * k, p) for j, x in enumerate(v)) % p
    ...                                 for k in range(n)]
    True
    """

    def __init__(self, W: int, n: int, p: int):
        self.n, self.p = n, p
        up = [1] * (2 * n - 1)            # W^C(m, 2), m < 2n - 1: C(m + 1, 2) = C(m, 2) + m
        step = 1                          # W^m
        for m in range(1, 2 * n - 1):
            up[m] = up[m - 1] * step % p
            step = step * W % p
        self.b = flint.nmod_poly(up, p)
        W_inv = pow(W, -1, p)
        down = [1] * n                    # W^-C(k, 2), k < n
        step = 1
        for k in range(1, n):
            down[k] = down[k - 1] * step % p
            step = step * W_inv % p
        self.down = down

    def transform(self, values: list[int], post: list[int] | None = None) -> list[int]:
        """``X_k`` (times ``post[k]`` when given: a scaling folded into the last pass)."""
        n, p, down = self.n, self.p, self.down
        # a_j = v_j W^-C(j,2) reversed: coefficient n - 1 + k of the product is the sum; the
        # product modulo x^(2n - 1) holds them all
        a = flint.nmod_poly([values[n - 1 - i] * down[n - 1 - i] % p for i in range(n)], p)
        c = a.mul_low(self.b, 2 * n - 1).coeffs()
        post = down if post is None else post
        return [int(c[n - 1 + k]) * post[k] % p if n - 1 + k < len(c) else 0 for k in range(n)]


@lru_cache(maxsize=None)
def _exponents(order: int, rows: int, d_x: int) -> tuple[int, ...]:
    """``i j mod order`` for the rows ``j < rows`` and columns ``i <= d_x`` of a Vandermonde
    matrix at the powers of a root of unity of that order (the same for every prime)."""
    return tuple(i * j % order for j in range(rows) for i in range(d_x + 1))


def _residues_by_fourier(e: dict, o: dict, n_t: int, d_x: int, p: int, s: int, w: int,
                         order: int, rows: int, c: int = 1, quotient: bool = False
                         ) -> tuple[list[int], list[int]] | None:
    """Modulo ``p``: the values at ``c w^j`` (``j < rows``, ``w`` of the given order) of
    ``R(+s) + R(-s)`` and ``R(+s) - R(-s)``, ``R(h) = Res_t(P, dP/dt)`` with ``P = e + h o``
    (divided by ``lc_t(P)`` with ``quotient``); None if the leading coefficient of ``P`` in
    ``t`` vanishes at one of the points."""
    Ce = flint.nmod_mat(d_x + 1, n_t + 1, p)
    Co = flint.nmod_mat(d_x + 1, n_t + 1, p)
    for (kt, kx), v in e.items():
        Ce[kx, kt] = v % p
    for (kt, kx), v in o.items():
        Co[kx, kt] = v % p
    # the Vandermonde matrix of the points c w^j: entry (j, i) is c^i w^(i j mod order)
    w_pow = list(accumulate(repeat(w, order - 1), lambda a, b: a * b % p, initial=1))
    exponents = _exponents(order, rows, d_x)           # row-major, d_x + 1 a row
    if c == 1:
        V = flint.nmod_mat(rows, d_x + 1, [w_pow[k] for k in exponents], p)
    else:
        c_pow = [pow(c, i, p) for i in range(d_x + 1)]
        V = flint.nmod_mat(rows, d_x + 1, [w_pow[k] * c_pow[q % (d_x + 1)] % p
                                           for q, k in enumerate(exponents)], p)
    values = []
    width = n_t + 1
    for sg in (s, p - s):
        flat = (V * (Ce + Co * sg)).entries()      # row j: P(t) at the point c w^j
        vals = []
        for j in range(0, rows * width, width):
            f = flint.nmod_poly(flat[j:j + width], p)
            if f.degree() != n_t:
                return None
            r = f.resultant(f.derivative())
            vals.append(int(r / f[n_t] if quotient else r))     # nmod: the inverse in C
        values.append(vals)
    plus, minus = values
    return ([(x + y) % p for x, y in zip(plus, minus)],
            [(x - y) % p for x, y in zip(plus, minus)])


def discriminant_parts_bivariate(P: flint.fmpq_mpoly, h2: Fraction, var: str = "t",
                                 param: str = "r", max_primes: int = MAX_PRIMES
                                 ) -> tuple[flint.fmpz_poly, flint.fmpz_poly, int]:
    """``A, B`` in ``Z[x]`` (``x`` the variable ``param``) with ``Res_t(P, dP/dt) = c (A(x) +
    h B(x))`` modulo ``h^2 = h2`` (``t`` the variable ``var``; ``P`` in ``t``, ``x`` and
    ``h``; ``c`` a positive rational; the resultant is the discriminant times the leading
    coefficient, so its roots are those of both), by multi-modular resultants; also the number
    of primes used. The reference route (one bivariate ``nmod_mpoly`` resultant per prime and
    sign), kept to check :func:`discriminant_parts` against.

    Exact, not probabilistic: with ``c P = e + h o`` (``e, o`` integer and coprime, ``c``
    rational), ``R = Res_t(c P, c P')`` has degree at most ``K' = 2 deg_t P - 1`` in ``h``;
    ``A = d^K sum R_2k h2^k`` and
    ``B = d^K sum R_2k+1 h2^k`` (``h2 = n / d``, ``K = K' // 2``) are integer polynomials whose
    coefficients are at most ``H sum_k n^k d^(K - k)``, ``H`` of :func:`resultant_bound`. The
    CRT runs until the product of the primes exceeds twice that bound; past ``max_primes``
    primes it gives up with a :class:`CertificationError`."""
    e, o, n_t, K, bound = _discriminant_setting(P, h2, var, param)
    den = h2.denominator
    A: dict = {}
    B: dict = {}
    M, used = 1, 0
    for p, s in primes_with_sqrt(h2):
        if M > 2 * bound:
            break
        if used >= max_primes:
            raise CertificationError(
                f"the discriminant of a polynomial of degree {n_t} in {var} needs more than "
                f"{max_primes} primes of 62 bits")
        ctx = flint.nmod_mpoly_ctx.get((var, param), modulus=p, ordering="lex")
        res = []
        for sg in (s, p - s):
            terms = {k: c % p for k, c in e.items()}
            for k, c in o.items():
                terms[k] = (terms.get(k, 0) + c * sg) % p
            Pp = ctx.from_dict({k: c for k, c in terms.items() if c})
            res.append(Pp.resultant(Pp.derivative(var), var) if Pp.degrees()[0] == n_t else None)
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
        crt_into(A, a, M, p)
        crt_into(B, b, M, p)
        M *= p
        used += 1
    return int_poly(A), int_poly(B), used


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

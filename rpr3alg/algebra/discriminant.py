"""The multi-modular discriminant of a polynomial over ``Q(h)``, ``h^2 = h2`` (the critical
values of ``rho1``): residues modulo primes in which ``h2`` is a square, by evaluation at roots
of unity (an inverse Fourier transform, :class:`Chirp`), joined by the Chinese remainder theorem
up to a proven bound."""
from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache
from itertools import accumulate, repeat

import flint

from ..core.errors import CertificationError
from .norms import int_poly, split_in_root


#: A cap on the primes of :func:`discriminant_parts` (about 124k bits; 206 suffice for the
#: paper's manipulator).
MAX_PRIMES = 2000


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

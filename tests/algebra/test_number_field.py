"""Polynomials over a number field ``K = Q[t]/(m)``: inverses, and the exact gcd whose degree
counts the common roots (checked on polynomials built from known roots)."""
import random

import flint
import pytest

from rpr3alg.algebra.number_field import field_inverse, number_field_gcd

q = lambda *c: flint.fmpq_poly(list(c))       # noqa: E731  (a polynomial from coefficients)
CUBIC = q(-2, 0, 0, 1)                         # K = Q(2^(1/3)): t^3 = 2


@pytest.mark.parametrize("seed", range(5))
def test_field_inverse_is_an_inverse(seed):
    rng = random.Random(seed)
    u = q(*[flint.fmpq(rng.randint(-9, 9), rng.randint(1, 5)) for _ in range(3)])
    if (u % CUBIC).is_zero():
        u += 1
    assert (u * field_inverse(u, CUBIC)) % CUBIC == 1


def test_field_inverse_refuses_zero_modulo_m():
    with pytest.raises(ZeroDivisionError):
        field_inverse(CUBIC * q(1, 1), CUBIC)


def _times(p, root):
    """``p * (x - root)`` in ``K[x]`` (coefficient lists, lowest first)."""
    out = [q(0)] * (len(p) + 1)
    for k, c in enumerate(p):
        out[k + 1] += c
        out[k] -= root * c
    return [c % CUBIC for c in out]


@pytest.mark.parametrize("common", [0, 1, 2])
def test_the_gcd_degree_is_the_number_of_common_roots(common):
    """``A`` and ``B`` share ``common`` roots among ``t``, ``t^2`` (roots in K) and have others
    apart: the gcd is the monic product of the shared factors."""
    t = q(0, 1)
    shared = [t, t * t][:common]
    A, B = [q(1)], [q(1)]
    for z in shared:
        A, B = _times(A, z), _times(B, z)
    A, B = _times(A, q(3)), _times(_times(B, q(-1)), t + 1)
    G = number_field_gcd(A, B, CUBIC)
    expected = [q(1)]
    for z in shared:
        expected = _times(expected, z)
    assert len(G) - 1 == common and G == expected

"""Exact critical values of rho1 (from the discriminant of Q) against a fine certified sweep."""
from fractions import Fraction


from rpr3alg.critical import critical_values
from rpr3alg.sweep import sweep_counts

_cache = {}


def crit(paper):
    if "c" not in _cache:
        _cache["c"] = critical_values(paper, Fraction("0.05"), Fraction(50))
    return _cache["c"]


def count_at(criticals, first_count, rho1):
    n = first_count
    for c in criticals:
        if c.hi < rho1:
            n = c.after
    return n


def test_critical_values_explain_a_fine_sweep(paper):
    """Between two consecutive critical values every sampled slice has the same count, and every
    change of count seen by the sweep is bracketed by a critical value."""
    criticals, gaps, cands, primes = crit(paper)
    assert all(c.hi - c.lo <= Fraction(1, 10**12) for c in criticals)
    first = gaps[0][1]
    rho1s = [Fraction(k, 40) for k in range(2, 2001)]            # step 0.025
    counts = sweep_counts(paper, rho1s, 30, workers=2)
    for r, n, _ in counts:
        assert n == count_at(criticals, first, r), float(r)
    for (r0, n0, _), (r1, n1, _) in zip(counts, counts[1:]):
        if n0 != n1:
            assert any(r0 < c.lo and c.hi < r1 for c in criticals), (float(r0), float(r1))


def test_the_window_of_eight_cusps_near_27(paper):
    criticals, *_ = crit(paper)
    start = [c for c in criticals if Fraction("26.78") < c.lo < Fraction("26.79")]
    assert len(start) == 1 and (start[0].before, start[0].after) == (6, 8)
    # it ends where the ten-cusp window opens, near 28.095
    end = [c for c in criticals if c.lo > start[0].hi][0]
    assert (end.before, end.after) == (8, 10) and Fraction(28) < end.lo < Fraction("28.1")


def test_counts_of_section_5_from_the_critical_values(paper):
    criticals, gaps, *_ = crit(paper)
    first = gaps[0][1]
    for r, n in [("0.05", 0), ("2", 2), ("2.8", 4), ("6", 6), ("17", 6), ("27", 8), ("31", 4)]:
        assert count_at(criticals, first, Fraction(r)) == n, r

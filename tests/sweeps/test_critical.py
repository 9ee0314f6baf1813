"""Exact critical values of rho1 (from the discriminant of Q) against a fine certified sweep."""
from fractions import Fraction

from rpr3alg.sweeps.critical import critical_values
from rpr3alg.sweeps.sweep import sweep_counts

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


def test_filter_candidates_are_where_Q_meets_another_factor(paper):
    """The candidates for a change of the triple-solution filter's verdict: at each, Q and
    another factor of the kernel resultant share a root t (a second route: the roots of the
    other factor in balls at 300 bits, Q evaluated there, against a nearby rho1)."""
    import flint

    from rpr3alg.core.balls import h_ball, specialize, working_digits
    from rpr3alg.core.polys import degree
    from rpr3alg.sweeps.sweep import symbolic_factors
    _, _, cands, _ = crit(paper)
    Q, cofactors = symbolic_factors(paper)
    meets = [r for r, kind in cands if kind == "Q meets another factor of the resultant"]
    assert meets, "the paper's geometry has such candidates in [0.05, 50]"

    def closest(rho1, sign):
        """min over roots z of the other factors of |Q(z)| / ||Q||, at rho1 and h = sign *
        sqrt(h2) (a root of the norm is a root for +h or for -h)."""
        vals = {"h": sign * h_ball(paper.h2), "r": rho1}
        q = specialize(Q, "t", vals)
        scale = sum(abs(c) for c in q.coeffs())
        best = None
        for G in cofactors:
            if degree(G, "t") <= 0:
                continue
            for z in specialize(G, "t", vals).roots(tol=flint.arb(10) ** -80, maxprec=4000):
                v = (abs(q(z)) / scale / max(flint.arb(1), abs(z)) ** 24).upper()
                best = v if best is None or v < best else best
        return best

    with working_digits(90):
        for r in meets:
            at = [closest(r.mid(), sign) for sign in (1, -1)]
            sign = 1 if at[0] < at[1] else -1
            away = closest(r.mid() + flint.arb("0.01"), sign)
            assert min(at) < flint.arb(10) ** -40 < flint.arb(10) ** -12 < away, (r, at, away)
    # and they are candidates only: no count changes at any of them (the filter keeps its
    # verdict on the paper's manipulator), so the critical values are those of the discriminant
    criticals, *_ = crit(paper)
    assert all(set(c.kind.split(" + ")) <= {"discriminant of Q", "leading coefficient of Q"}
               for c in criticals)

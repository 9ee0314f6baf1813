"""Step 7, the triple-solution check, and the paper's Table 1 and Section 5 counts."""
import json
import math
from fractions import Fraction

import flint
import mpmath
import pandas as pd
import pytest

from rpr3alg.core.balls import arb_q, h_ball, specialize, working_digits
from rpr3alg.steps.cusps import cusp_label
from rpr3alg.steps.direct_kinematics import triple_solution_check
from rpr3alg.steps.direct_kinematics import pellet_count, sextic_at

from ..helpers import DATA


def _truncates_to(value: float, printed: float) -> bool:
    """The paper truncates toward zero to two decimals."""
    return abs(value - printed) <= 0.01 and math.trunc(value * 100) / 100 == printed


def test_table_1(analysed, paper):
    table = pd.read_csv(DATA / "paper_table1.csv")
    cusps = analysed(paper, "14.98").cusps
    assert len(cusps) == 6
    found = [(float(c.alpha_deg.mid()), float(c.theta1_deg.mid()), float(c.rho2.mid()),
              float(c.rho3.mid())) for c in cusps]
    for row in table.itertuples():
        printed = (row.alpha_deg, row.theta1_deg, row.rho2, row.rho3)
        matches = [f for f in found if all(_truncates_to(v, p) for v, p in zip(f, printed))]
        assert len(matches) == 1, f"cusp {row.cusp} of Table 1 not reproduced"


# Section 5 of the paper (and Fig. 3 for 17).
SECTION_5 = [("0.05", 0), ("2", 2), ("2.8", 4), ("6", 6), ("17", 6), ("27", 8), ("31", 4)]


@pytest.mark.parametrize("rho1,count", SECTION_5)
def test_section_5_cusp_counts(analysed, paper, rho1, count):
    assert len(analysed(paper, rho1).cusps) == count


@pytest.mark.parametrize("rho1", ["14.98", "27", "28.1"])
def test_cusps_are_triple_roots_by_a_second_route(analysed, paper, rho1):
    """mpmath's roots of the direct kinematics sextic at the cusp's leg lengths: three of them
    within a tiny cluster around the cusp's tan(alpha/2)."""
    mpmath.mp.dps = 80
    with working_digits(90):
        for c in analysed(paper, rho1).cusps:
            r1 = arb_q(Fraction(rho1))
            f = sextic_at(paper, h_ball(paper.h2), r1 * r1, c.rho2 * c.rho2, c.rho3 * c.rho3)
            coeffs = [mpmath.mpf(x.real.mid().str(85, radius=False)) for x in f.coeffs()]
            roots = mpmath.polyroots(list(reversed(coeffs)), maxsteps=400, extraprec=600)
            a = mpmath.mpf(c.a.mid().str(85, radius=False))
            near = [z for z in roots if abs(z - a) < mpmath.mpf(10) ** -20]
            assert len(near) == 3


def test_pellet_counts_multiplicities():
    with working_digits(40):
        x = flint.acb(flint.fmpq(1, 3))
        f = flint.acb_poly.from_roots([x, x, x, 2, -1, 5])
        r = flint.arb(10) ** -5
        assert pellet_count(f, x, r) == 3
        g = flint.acb_poly.from_roots([x, x, 2, -1, 5, 7])
        assert pellet_count(g, x, r) == 2
        assert pellet_count(g, flint.acb(10), r) == 0


def test_fold_point_is_not_a_cusp(paper, paper_derived):
    """A point of the singular curve that is not a cusp is a double direct-kinematic root:
    the check reports multiplicity 2 (a rejection, with the reason)."""
    rho1 = Fraction("14.98")
    with working_digits(60):
        t = flint.arb(flint.fmpq(1, 3))
        f = specialize(paper_derived.F1, "a",
                       {"t": t, "h": h_ball(paper.h2), "r": arb_q(rho1)})
        roots = [z for z in f.roots(tol=flint.arb(10) ** -60) if abs(z.imag) < 1e-40]
        assert roots
        for z in roots:
            chk = triple_solution_check(paper, rho1, z.real, t, 60, paper_derived.DK)
            assert chk.multiplicity == 2 and not chk.is_cusp


def test_cusp_labels():
    assert [cusp_label(i) for i in (0, 1, 25, 26, 27)] == ["A", "B", "Z", "AA", "AB"]


@pytest.mark.parametrize("method", ["paper", "kernel"])
def test_flat_platform_second_geometry(analysed, second, method):
    """The paper's second manipulator (flat platform, h = 0): 4 cusps at rho1 = 5 (Fig. 7,
    ALGORITHM.md), by both routes, each a certified triple root."""
    res = analysed(second, "5", method, 60)
    assert len(res.cusps) == 4 and all(c.multiplicity == 3 for c in res.cusps)


def test_flat_platform_E1_is_degenerate(second, paper_derived):
    """Why the paper route needs K for a flat platform: at h = 0, E1 contains F1^2."""
    from rpr3alg.steps.pipeline import derived
    d = derived(second)
    E0 = d.E1.subs({"h": flint.fmpq(0)})
    F0 = d.F1.subs({"h": flint.fmpq(0)})
    q, r = divmod(E0, F0 * F0)
    assert r.is_zero() and not E0.is_zero()


def test_triple_check_in_the_chart_at_infinity(analysed, paper):
    """The same cusp checked through cot(alpha/2) (the chart used near alpha = 180 degrees)."""
    with working_digits(90):
        for c in analysed(paper, "14.98").cusps[:2]:
            b = 1 / c.a
            chk = triple_solution_check(paper, Fraction("14.98"), b, c.t, 90, chart="1/a")
            assert chk.multiplicity == 3
            assert abs(float(chk.alpha_deg.mid()) % 360 - float(c.alpha_deg.mid()) % 360) < 1e-12


def test_triple_check_in_the_rotated_chart(analysed, paper):
    """The same cusp checked through tan((alpha - 90 deg)/2) (the chart used where F1 has roots
    at both alpha = 0 and 180 degrees)."""
    with working_digits(90):
        for c in analysed(paper, "14.98").cusps[:2]:
            u = (c.a - 1) / (c.a + 1)     # a = (1 + u) / (1 - u)
            chk = triple_solution_check(paper, Fraction("14.98"), u, c.t, 90, chart="a+90")
            assert chk.multiplicity == 3
            assert abs(float(chk.alpha_deg.mid()) % 360 - float(c.alpha_deg.mid()) % 360) < 1e-12


def test_a_fourth_close_solution_is_undecided_not_a_rejection():
    """Near a congruent design (equilateral base and platform, A3y = 0.8660254) a fourth solution
    of the direct kinematics lies within 1e-8 of four of the six cusps at rho1 = 0.7. Pellet's
    count of 4 in the disk proves nothing about the three of the cusp: at 40 digits the check
    used to reject them (2 cusps); it now says the precision is not enough, and at 90 digits
    the six are separated and certified."""
    from rpr3alg.core.errors import CertificationError
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps.pipeline import analyse_slice
    g = Geometry.from_text("near_congruent", {"A2x": "1", "A3x": "0.5", "A3y": "0.8660254",
                                              "d1": "1", "d2": "1", "d3": "1"})
    with pytest.raises(CertificationError, match="4 solutions of the direct kinematics lie "
                                                 "within .* raise precision_digits"):
        analyse_slice(g, "0.7", "paper", 40)
    res = analyse_slice(g, "0.7", "paper", 90)
    assert len(res.cusps) == 6 and {c.multiplicity for c in res.checks} == {3}


# --- a valid slice gets its answer ---------------------------------------------

def test_the_stage_raises_its_precision_by_itself(tmp_path, paper):
    """At rho1 = 4.1990122982 a cusp lies within 1e-6 degrees of (alpha, theta1) =
    (180, 0), near a node of the singular curve; at the default 90 digits its triple-solution
    check stays undecided and the cusps stage used to stop with a CertificationError. It now
    tries 300 digits by itself (roots and couples computed again from Q and J, K at 300
    digits), records the precision used, and proves 6 cusps; each is a triple root of the
    direct-kinematics sextic by mpmath."""
    from ..helpers import sextic_roots_near, slice_stages
    out = slice_stages(tmp_path, paper, "4.1990122982", "kernel")
    side = json.loads(out["sidecar"].read_text())
    assert side["parameters"]["precision_digits"] == 90
    assert side["summary"]["digits_tried"] == [90, 300]
    assert side["summary"]["digits_used"] == 300 and side["summary"]["complete"] == "proved"
    cusps = pd.read_csv(out["cusps"])
    assert len(cusps) == 6
    for c in cusps.itertuples():
        assert sextic_roots_near(paper, "4.1990122982", c.alpha_ball, c.rho2_ball,
                                 c.rho3_ball) == 3


def test_a_slice_undecided_at_every_precision_says_what_was_tried():
    """Past the cap of precision_digits the error lists the precisions tried and no longer
    advises to raise precision_digits."""
    from rpr3alg.core.balls import escalated, precision_ladder
    from rpr3alg.core.errors import CertificationError
    tried = []

    def never(d):
        tried.append(d)
        raise CertificationError(f"undecided at {d} digits; raise precision_digits")
    with pytest.raises(CertificationError) as exc:
        escalated(never, 90, "cusps of x at rho1 = 1", log=lambda line: None)
    assert tried == list(precision_ladder(90)) == [90, 300, 1000, 2000]
    assert "90, 300, 1000, 2000 digits" in str(exc.value)
    assert "raise precision_digits" not in str(exc.value)
    assert escalated(lambda d: d, 300, "x", log=lambda line: None) == (300, 300, (300,))

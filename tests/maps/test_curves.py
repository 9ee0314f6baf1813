"""The traced singular curve: complete, without gaps, through every cusp."""
from fractions import Fraction

import flint
import numpy as np
import pytest

from rpr3alg.core.balls import arb_q, h_ball, specialize, working_digits
from rpr3alg.maps.curves import curves_table, trace_singular_curve

from ..helpers import TOL, stage_outputs


@pytest.mark.parametrize("rho1", ["14.98", "0.05", "27"])
def test_no_gap_along_a_branch(paper, traced, rho1):
    tab = traced(paper, rho1)
    for _, grp in tab.groupby("branch"):
        xy = grp[["rho2", "rho3"]].to_numpy()
        assert np.hypot(*np.diff(xy, axis=0).T).max() <= TOL
        if grp["closed"].iloc[0]:
            assert np.hypot(*(xy[-1] - xy[0])) <= TOL


@pytest.mark.parametrize("rho1", ["14.98", "27"])
def test_no_piece_missing(paper, paper_derived, traced, rho1):
    """Independent check: every certified real root alpha of F1 on a grid of theta1 values
    (not the seed grid) lies on the traced curve."""
    assert_no_piece_missing(paper, paper_derived.F1, rho1, traced(paper, rho1), 53)


def assert_no_piece_missing(g, F1, rho1: str, tab, n: int) -> None:
    """Every certified real root alpha of ``F1`` on ``n`` values of theta1 lies on the traced
    curve ``tab`` (within 0.03 rad on the torus)."""
    pts = np.radians(tab[["alpha_deg", "theta1_deg"]].to_numpy())
    with working_digits(30):
        for th in np.linspace(-3.1, 3.1, n):
            t = arb_q(Fraction(np.tan(th / 2)).limit_denominator(10**9))
            f = specialize(F1, "a", {"t": t, "h": h_ball(g.h2), "r": arb_q(Fraction(rho1))})
            thq = 2 * np.arctan(float(t.mid()))
            for z in f.roots(tol=flint.arb(10) ** -20):
                if abs(float(z.imag.mid())) > 1e-12:
                    continue
                al = 2 * np.arctan(float(z.real.mid()))
                da = (pts[:, 0] - al + np.pi) % (2 * np.pi) - np.pi
                dt = (pts[:, 1] - thq + np.pi) % (2 * np.pi) - np.pi
                assert np.hypot(da, dt).min() < 0.03, (th, al)


@pytest.mark.parametrize("rho1", ["14.98", "27"])
def test_cusps_lie_on_the_curve_where_it_turns_back(analysed, paper, traced, rho1):
    tab = traced(paper, rho1)
    xy = tab[["rho2", "rho3"]].to_numpy()
    for c in analysed(paper, rho1, "kernel", 30).cusps:
        p = np.array([float(c.rho2.mid()), float(c.rho3.mid())])
        d = np.hypot(*(xy - p).T)
        k = int(np.argmin(d))
        assert d[k] < TOL
        branch = tab.iloc[k]["branch"]
        idx = np.where(tab["branch"].to_numpy() == branch)[0]
        pos = int(np.where(idx == k)[0][0])
        arm = xy[idx]
        # points 0.4 length units away along the curve on either side
        steps = max(1, int(0.4 / TOL * 1.2))
        v1 = arm[(pos + steps) % len(arm)] - arm[pos]
        v2 = arm[(pos - steps) % len(arm)] - arm[pos]
        cos = v1 @ v2 / np.linalg.norm(v1) / np.linalg.norm(v2)
        assert cos > 0.8, (float(c.theta1_deg.mid()), cos)   # both arms leave the same way


def test_a_regular_point_does_not_turn_back(paper, traced):
    tab = traced(paper, "14.98")
    xy = tab[["rho2", "rho3"]].to_numpy()
    k = len(xy) // 3
    v1, v2 = xy[k + 8] - xy[k], xy[k - 8] - xy[k]
    assert v1 @ v2 / np.linalg.norm(v1) / np.linalg.norm(v2) < -0.8


def test_flat_platform_curves(second, traced):
    tab = traced(second, "5")
    assert tab["branch"].nunique() >= 1 and len(tab) > 100


def test_a_branch_at_the_step_cap_fails_loudly(paper, paper_derived):
    """The tracer used to return a branch cut at its cap as if it ended at a singular point."""
    import math

    from rpr3alg.maps.curves import TrigCurve, Tracer, _float_coefficients
    from rpr3alg.core.errors import LimitError
    rho1 = Fraction(17)
    try:
        C = _float_coefficients(paper_derived.F1, paper.h2, rho1)
    except TypeError:                                 # the former signature (h as a float)
        C = _float_coefficients(paper_derived.F1, math.sqrt(float(paper.h2)), rho1)
    curve = TrigCurve(C)
    tracer = Tracer(curve, paper, rho1, 0.05)
    th = 0.3
    a0 = curve.alphas_at(th)[0]
    a0, t0, ok = tracer.correct(a0, th)
    assert ok
    pts, closed = tracer.trace(a0, t0, 1.0, max_steps=100_000)   # the branch closes: fine
    assert closed
    with pytest.raises(LimitError) as err:
        tracer.trace(a0, t0, 1.0, max_steps=50)
    msg = str(err.value)
    assert "50 steps" in msg and "0.05" in msg and "curves.tolerance" in msg


def test_curves_run_records_the_tolerance_it_used(tmp_path, paper, paper_derived):
    import json

    from rpr3alg.core.artifacts import write_poly
    from rpr3alg.maps.curves import default_tolerance, run
    write_poly(tmp_path / "F1.poly", "F1", paper_derived.F1, "F1")
    outs = stage_outputs("curves", tmp_path)
    rho1 = Fraction("0.05")
    run(F1=str(tmp_path / "F1.poly"), geometry=paper, rho1=rho1, tolerance=None, **outs)
    side = json.loads((tmp_path / "curves.json").read_text())
    assert Fraction(side["parameters"]["tolerance"]) == default_tolerance(paper, rho1)
    assert side["parameters"]["tolerance_source"].startswith("default")
    run(F1=str(tmp_path / "F1.poly"), geometry=paper, rho1=rho1, tolerance="0.25", **outs)
    side = json.loads((tmp_path / "curves.json").read_text())
    assert side["parameters"]["tolerance"] == "0.25"
    assert side["parameters"]["tolerance_source"] == "config"


def test_a_large_base_is_traced_completely_with_the_defaults():
    """A base 100 times the platform: the default tolerance follows the slice, so the curve
    is traced whole (closed branches, no gap above the tolerance) in a few thousand steps."""
    import time

    from rpr3alg.maps.curves import default_tolerance, step_cap
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps.pipeline import derived
    g = Geometry.from_text("base1500", {"A2x": "1500", "A3x": "300", "A3y": "1200",
                                        "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    rho1 = Fraction(1000)
    F1 = derived(g).F1
    t0 = time.perf_counter()
    branches = trace_singular_curve(F1, g, rho1)
    elapsed = time.perf_counter() - t0
    tol = float(default_tolerance(g, rho1))
    tab = curves_table(branches, g, rho1)
    assert len(branches) >= 1 and all(b.closed for b in branches)
    for _, grp in tab.groupby("branch"):
        xy = grp[["rho2", "rho3"]].to_numpy()
        assert np.hypot(*np.diff(xy, axis=0).T).max() <= tol
    assert max(len(b.alpha) for b in branches) < step_cap(g, rho1, default_tolerance(g, rho1)) / 10
    assert elapsed < 30


# --- the curve's own scale ------------------------------------------------------------

SLIVER = {"A2x": "15.91", "A3x": "0", "A3y": "10", "d1": "17.04", "d2": "17.0399", "d3": "0.0002"}
TINY_A3 = {"A2x": "15.91", "A3x": "1e-6", "A3y": "1e-6", "d1": "17.04", "d2": "16.54",
           "d3": "20.84"}
M7_19 = {"A2x": "19.43", "A3x": "9.49", "A3y": "10.77", "d1": "23.37", "d2": "11.13",
         "d3": "21.86"}     # the best design of the maximum-cusp study of seed 7


def assert_traced_whole(g, rho1: str, branches) -> None:
    """Every branch closed, no gap in the joint plane above the default tolerance, and every
    certified real root alpha of F1 on a grid of theta1 values (not the tracer's seeds) on
    the traced curve."""
    from rpr3alg.maps.curves import default_tolerance
    from rpr3alg.steps.derive import derived
    tol = float(default_tolerance(g, Fraction(rho1)))
    tab = curves_table(branches, g, Fraction(rho1))
    assert all(b.closed for b in branches)
    for _, grp in tab.groupby("branch"):
        xy = grp[["rho2", "rho3"]].to_numpy()
        assert np.hypot(*np.diff(xy, axis=0).T).max() <= tol
    assert_no_piece_missing(g, derived(g).F1, rho1, tab, 31)


@pytest.mark.parametrize("design,rho1", [(SLIVER, "14.98"), (TINY_A3, "14.98"),
                                         (M7_19, "7.4113")])
def test_a_curve_near_an_avoided_crossing_is_traced_with_the_defaults(design, rho1):
    """A sliver platform (d3 = 0.0002), a base joint A3 = (1e-6, 1e-6) and the
    design m7_19 of the seed-7 study: two pieces of the singular curve pass within a hair of
    each other (a near-node), the tracer jumped from one to the other as through a node and
    ran on around the torus to its step cap (144,376 steps for m7_19). A reversal of the
    gradient is now accepted only at a node's step size: each branch closes, whole."""
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps.derive import derived
    g = Geometry.from_text("near_node", design)
    branches = trace_singular_curve(derived(g).F1, g, Fraction(rho1))
    assert_traced_whole(g, rho1, branches)


def test_the_step_cap_message_states_the_tolerance_used(paper, paper_derived):
    """The message at the step cap says which tolerance was used and where it came from (it
    advised raising curves.tolerance "(the default is 0.05)" when the tolerance was auto)."""
    from rpr3alg.core.errors import LimitError
    with pytest.raises(LimitError) as err:
        trace_singular_curve(paper_derived.F1, paper, Fraction(17), max_steps=50)
    msg = str(err.value)
    assert "tolerance (largest gap in the joint plane) 0.05 length units, set by " \
        "curves.tolerance: auto" in msg and "above the 0.05 used" in msg
    with pytest.raises(LimitError) as err:
        trace_singular_curve(paper_derived.F1, paper, Fraction(17), "0.2", max_steps=50)
    assert "0.2 length units, set by curves.tolerance in the config" in str(err.value)


def test_congruent_design_draws_its_singular_line():
    """A congruent design: the line alpha0 + 180 deg, singular all along but not in the reduced
    F1, is one closed branch; at its points the Jacobian of (rho2^2, rho3^2) with respect to
    (theta1, alpha), by central differences, is singular."""
    import math

    from rpr3alg.core.geometry import Geometry
    from rpr3alg.maps.curves import joint_coordinates
    from rpr3alg.steps.derive import derived
    g = Geometry.from_text("c", {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5",
                                 "d3": "3"})
    rho1 = Fraction(2)
    line = trace_singular_curve(derived(g).F1, g, rho1)[-1]
    assert line.closed and np.allclose(line.alpha, math.pi) and len(line.theta) > 100
    for th in line.theta[::97]:
        def f(alpha, theta):
            r2, r3 = joint_coordinates(g, rho1, np.array([alpha]), np.array([theta]))
            return np.array([r2[0] ** 2, r3[0] ** 2])
        e = 1e-6
        jac = np.column_stack([(f(math.pi, th + e) - f(math.pi, th - e)) / (2 * e),
                               (f(math.pi + e, th) - f(math.pi - e, th)) / (2 * e)])
        assert abs(np.linalg.det(jac)) < 1e-5 * np.abs(jac).max() ** 2

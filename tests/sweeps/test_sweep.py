"""Sweeps: Q with rho1 symbolic, certified slices in milliseconds, the same counts as the full
pipeline."""
from fractions import Fraction

import pytest

from rpr3alg.core.polys import degrees, fmpq, normalize
from rpr3alg.sweeps.sweep import Sweeper, sweep_counts, symbolic_Q


def test_symbolic_Q_degrees(paper):
    Q = symbolic_Q(paper)
    assert [degrees(Q)[v] for v in "thr"] == [24, 8, 10]  # ALGORITHM.md


@pytest.mark.parametrize("rho1", ["2", "14.98", "27"])
def test_symbolic_Q_specialises_to_the_slice_Q(analysed, paper, rho1):
    """Second route: Q(t, h, rho1) at the slice equals the slice's own Q (up to a constant)."""
    Q = symbolic_Q(paper).subs({"r": fmpq(Fraction(rho1))})
    assert normalize(Q) == analysed(paper, rho1, "kernel").Q


def test_sweep_counts_agree_with_the_pipeline(analysed, paper):
    rho1s = ["0.05", "2", "2.8", "6", "17", "27", "31", "4.2"]
    counts = sweep_counts(paper, [Fraction(r) for r in rho1s], digits=30, workers=2)
    for (_, n, route), text in zip(counts, rho1s):
        assert n == len(analysed(paper, text, "kernel", 30).cusps), text
        assert route == "symbolic Q"


def test_sweep_cusps_are_the_pipeline_cusps(analysed, paper):
    s = Sweeper(paper, 30)
    fast = s.slice(Fraction("14.98"))
    full = analysed(paper, "14.98")
    assert [round(float(c.theta1_deg.mid()), 10) for c in fast.cusps] == \
        [round(float(c.theta1_deg.mid()), 10) for c in full.cusps]


def test_ten_cusps_at_rho1_28_1(analysed, paper):
    """Beyond the paper ("no manipulators were found with more than eight cusp points"): the
    paper's own manipulator has ten certified cusps in the slice rho1 = 28.1, by both routes and
    by the sweep; each is checked as a triple root by mpmath in test_cusps."""
    assert len(analysed(paper, "28.1", "paper").cusps) == 10
    assert len(analysed(paper, "28.1", "kernel").cusps) == 10
    assert sweep_counts(paper, [Fraction("28.1")], 30)[0][1] == 10


def test_an_undecided_slice_is_retried_at_more_digits():
    """Geometry 500 of the seeded study (seed 1) has, at this gap sample of its critical
    values, a couple whose triple-solution check stays undecided at the study's 30 digits (a
    fourth direct-kinematic solution within 1e-6). The sweep retries it at 60 digits instead of
    stopping the study, and the count is the exact pipeline's at 60 digits by the paper route
    (resultant of F1 and E1, not the kernel's)."""
    from rpr3alg.core.errors import CertificationError
    from rpr3alg.steps.pipeline import analyse_slice
    from rpr3alg.studies.max_cusps import study_geometries
    g = study_geometries(1, 501, [])[500]
    rho1 = Fraction(2573766941267917, 333363893275731)
    with pytest.raises(CertificationError, match="raise precision_digits"):
        analyse_slice(g, rho1, "kernel", 30)
    s = Sweeper(g, 30).slice(rho1)
    assert s.technique == "exact pipeline, 60 digits"
    paper_route = analyse_slice(g, rho1, "paper", 60).cusps
    assert len(s.cusps) == len(paper_route) == 8
    for a, b in zip(s.cusps, paper_route):
        assert a.rho2.overlaps(b.rho2) and a.rho3.overlaps(b.rho3)


# --- a sweep never stops for one slice -----------------------------------------

def test_a_sweep_goes_through_the_slice_of_a_cusp_at_theta1_alpha_0():
    """A cusp at exactly (theta1, alpha) = (0, 0) at rho1 = 77 made the kernel route
    "undecided up to 240 digits", and with it every sweep over 77 (m.sweep("70", "80", "1")
    aborted whole). The slice is decided (the root of Q decided exactly by the exact
    pipeline), the sweep goes on, and its cusps are triple roots of the sextic by mpmath."""
    from rpr3alg.core.balls import working_digits
    from rpr3alg.core.geometry import Geometry
    from ..helpers import CUSP_AT_ORIGIN, sextic_roots_near
    g = Geometry.from_text("cusp_at_origin", CUSP_AT_ORIGIN)
    counts = sweep_counts(g, [Fraction(76), Fraction(77), Fraction(78)], 30)
    assert [c for _, c, _ in counts] == [4, 6, 6]
    assert counts[1][2].startswith("exact pipeline")
    s = Sweeper(g, 30).slice(Fraction(77))
    with working_digits(30):
        for c in s.cusps:
            assert sextic_roots_near(g, "77", c.alpha_deg.str(30), c.rho2.str(30),
                                     c.rho3.str(30)) == 3


def test_a_slice_no_route_decides_is_listed_and_the_sweep_goes_on(tmp_path, monkeypatch, paper):
    """A slice that neither route decides at any precision (simulated: the exact pipeline
    made to fail at rho1 = 15) is a row of the sweep with no count and the reasons as its
    route; the other slices are counted, the merge and its figure are made, and the sidecars
    list the undecided slice."""
    import json
    import pandas as pd
    from rpr3alg.core.errors import CertificationError
    from rpr3alg.sweeps import sweep as sw
    from ..helpers import poly_file, stage_outputs

    def fast(self, rho1):
        if rho1 == 15:
            raise CertificationError("simulated")
        return real_fast(self, rho1)

    def never(g, rho1, route, digits):
        raise CertificationError(f"simulated at {digits} digits")
    real_fast = sw.Sweeper._fast
    monkeypatch.setattr(sw.Sweeper, "_fast", fast)
    monkeypatch.setattr(sw, "analyse_slice", never)
    Q = poly_file(tmp_path, symbolic_Q(paper), "Q_symbolic.poly")
    out = stage_outputs("sweep_batch", tmp_path, batch=0)
    sw.run_sweep_batch(str(Q), paper, (Fraction(14), Fraction(16), Fraction(1)), 0, 1, 30,
                       **out)
    table = pd.read_csv(out["table"], dtype=str, keep_default_na=False)
    assert list(table["cusps"]) == ["6", "", "6"]
    assert table["route"][1].startswith("undecided: kernel route up to 240 digits")
    assert "paper route up to 240 digits" in table["route"][1]
    assert json.loads(open(out["sidecar"]).read())["summary"]["undecided"] == ["15"]
    merged = stage_outputs("sweep", tmp_path)
    sw.run([out["table"]], [out["cusps"]], "", "", **merged)
    summary = json.loads(open(merged["sidecar"]).read())["summary"]
    assert summary["undecided"] == ["15"] and summary["max_cusps"] == 6

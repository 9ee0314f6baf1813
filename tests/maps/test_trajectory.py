"""Non-singular assembly-mode changing trajectories around cusps, and the contrast."""
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rpr3alg.steps.cusps import cusp_label
from rpr3alg.maps.trajectory import change_mode_around, contrast_loop, leg_length_error, summary_of

from ..helpers import stage_outputs


def _cusps(analysed, g, rho1):
    return pd.DataFrame([{"cusp": cusp_label(i), "alpha_deg": float(c.alpha_deg.mid()),
                          "theta1_deg": float(c.theta1_deg.mid()), "rho2": float(c.rho2.mid()),
                          "rho3": float(c.rho3.mid())}
                         for i, c in enumerate(analysed(g, rho1, "kernel", 30).cusps)])


@pytest.mark.parametrize("rho1,cusp", [("14.98", "B"), ("17", "D"), ("27", "B")])
def test_loop_around_a_cusp_changes_the_mode(analysed, paper, traced, rho1, cusp):
    cusps = _cusps(analysed, paper, rho1)
    c = cusps[cusps["cusp"] == cusp].iloc[0]
    res = change_mode_around(paper, Fraction(rho1), traced(paper, rho1), (c.rho2, c.rho3),
                             (math.radians(c.alpha_deg), math.radians(c.theta1_deg)), 0.5)
    s = summary_of(paper, Fraction(rho1), res)
    assert res.path.complete and s["mode_changed"]
    # the end is another assembly mode of the same leg lengths (checked against a certified
    # direct-kinematics solve at the start point)
    assert s["end_is_an_assembly_mode_of_the_start"]
    # bounded away from the singular set: |det| stays well above 0 along the whole path
    assert s["min_abs_det"] > 0.5
    assert leg_length_error(paper, Fraction(rho1), res.path) < 1e-9
    # the loop is closed in the joint plane
    assert np.hypot(*(res.path.joint[-1] - res.path.joint[0])) < 1e-12


def test_loop_around_no_cusp_returns(analysed, paper, traced):
    cusps = _cusps(analysed, paper, "14.98")
    c = cusps[cusps["cusp"] == "B"].iloc[0]
    res = contrast_loop(paper, Fraction("14.98"), traced(paper, "14.98"),
                        cusps[["rho2", "rho3"]].to_numpy(), 0.5, (c.rho2, c.rho3))
    s = summary_of(paper, Fraction("14.98"), res)
    assert res.path.complete and not s["mode_changed"] and not s["encircles_cusp"]
    assert s["max_leg_length_error"] < 1e-9
    # it does cross the singular curve (twice): the count of modes changes along it
    from rpr3alg.steps.direct_kinematics import count_assembly_modes
    counts = set()
    for q in res.path.joint[::300]:
        try:
            counts.add(count_assembly_modes(paper, Fraction(14.98).limit_denominator(100),
                                            Fraction(f"{q[0]:.10f}"), Fraction(f"{q[1]:.10f}")))
        except Exception:
            pass
    assert len(counts) == 2


def test_middle_mode_cannot_go_round(analysed, paper, traced):
    """Of the three modes near the cusp, the middle one meets a fold on either side."""
    from rpr3alg.steps.direct_kinematics import assembly_modes
    from rpr3alg.maps.trajectory import SliceMap, loop_point, track, wedge_start
    cusps = _cusps(analysed, paper, "14.98")
    c = cusps[cusps["cusp"] == "B"].iloc[0]
    tab = traced(paper, "14.98")
    s0 = wedge_start(tab, np.array([c.rho2, c.rho3]), 0.5)
    p0 = loop_point((c.rho2, c.rho3), 0.5, s0)
    modes = [(float(q.alpha.mid()), float(q.theta1.mid()))
             for q in assembly_modes(paper, Fraction("14.98"), Fraction(f"{p0[0]:.15f}"),
                                     Fraction(f"{p0[1]:.15f}"))]
    m = SliceMap(paper, 14.98)
    complete = [any(track(m, (c.rho2, c.rho3), 0.5, s0, d, conf).complete for d in (1, -1))
                for conf in modes]
    assert complete.count(False) >= 1     # the middle one
    assert complete.count(True) >= 2      # the outer ones (and modes far from the cusp)


def test_trajectory_stage_writes_data_figures_and_animation(tmp_path, analysed, paper,
                                                           paper_derived, traced):
    import json

    from PIL import Image

    from rpr3alg.core.artifacts import write_poly, write_table
    from rpr3alg.maps.trajectory import run
    write_table(tmp_path / "curves.csv", traced(paper, "14.98"))
    _cusps(analysed, paper, "14.98").to_csv(tmp_path / "cusps.csv", index=False)
    write_poly(tmp_path / "DK.poly", "DK", paper_derived.DK, "")
    summary = run(curves=str(tmp_path / "curves.csv"), cusps=str(tmp_path / "cusps.csv"),
                  DK=str(tmp_path / "DK.poly"), geometry=paper, rho1=Fraction("14.98"), cusp="B",
                  radius=Fraction(1, 2), contrast=True,
                  **stage_outputs("trajectory", tmp_path, cusp="B"))
    assert summary["mode_changed"] and not summary["contrast"]["mode_changed"]
    table = pd.read_csv(tmp_path / "trajectory_B.csv")
    assert list(table.columns[:6]) == ["s", "rho1", "rho2", "rho3", "alpha_deg", "theta1_deg"]
    saved = json.loads((tmp_path / "trajectory_B_summary.json").read_text())
    assert saved["min_abs_det"] == summary["min_abs_det"]
    for name in ("joint", "config", "manipulator"):
        assert (tmp_path / f"trajectory_B_{name}.png").exists()
    gif = Image.open(tmp_path / "trajectory_B.gif")
    assert gif.n_frames > 10
    # every file the stage writes is listed by its sidecar, the empty contrast table
    # of a loop without contrast too (it was written, and listed by none)
    for contrast in (True, False):
        out = tmp_path / f"contrast_{contrast}"
        out.mkdir()
        outputs = stage_outputs("trajectory", out, cusp="B")
        if not contrast:
            run(curves=str(tmp_path / "curves.csv"), cusps=str(tmp_path / "cusps.csv"),
                DK=str(tmp_path / "DK.poly"), geometry=paper, rho1=Fraction("14.98"), cusp="B",
                radius=Fraction(1, 2), contrast=False, **outputs)
        else:
            for name in outputs.values():
                (tmp_path / Path(name).name).rename(name)
        sidecar = Path(outputs.pop("sidecar"))
        listed = {Path(k).name for k in json.loads(sidecar.read_text())["outputs"]}
        assert listed == {Path(p).name for p in outputs.values()} == \
            {p.name for p in out.iterdir()} - {sidecar.name}

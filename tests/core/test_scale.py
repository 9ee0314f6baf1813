"""The problem is homogeneous in lengths: a geometry and slice scaled by ``s`` have the same
singular curve in ``(alpha, theta1)``, their joint curve and box scaled by ``s``, and the same
mode counts. The float code must not care about the unit of length."""
import json
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

from rpr3alg.maps import curves, modes
from rpr3alg.core.artifacts import write_poly
from rpr3alg.steps.direct_kinematics import count_assembly_modes
from rpr3alg.core.errors import CertificationError
from rpr3alg.steps.pipeline import derived

from ..helpers import scaled_geometry

SCALES = ["1e-30", "1e6"]
FLOAT_SCALES = SCALES + ["1e-60", "1e60"]   # beyond the range of the unscaled floats
RHO1 = Fraction(17)
_stages: dict = {}


def stages(g, rho1, d, tmp):
    """curves + modes with the defaults (tolerance, box), in ``tmp``; the tables and sidecars."""
    if g.name not in _stages:
        write_poly(tmp / "F1.poly", "F1", d.F1, "F1")
        write_poly(tmp / "DK.poly", "DK", d.DK, "DK")
        c = curves.run(F1=str(tmp / "F1.poly"), geometry=g, rho1=rho1, tolerance=None,
                       table=str(tmp / "curves.csv"), sidecar=str(tmp / "curves.json"))
        outs = [str(tmp / n) for n in ("modes.csv", "regions.csv", "config_regions.csv",
                                       "config_modes.csv")]
        m = modes.run(DK=str(tmp / "DK.poly"), curves=str(tmp / "curves.csv"), geometry=g,
                      rho1=rho1, raster={"box": None, "resolution": 61, "config_resolution": 61},
                      **dict(zip(("modes", "regions", "config_regions", "config_modes"), outs)),
                      sidecar=str(tmp / "modes.json"))
        _stages[g.name] = {
            "curves_summary": c, "modes_summary": m,
            "curves": pd.read_csv(tmp / "curves.csv"), "modes": pd.read_csv(outs[0]),
            "regions": pd.read_csv(outs[1]), "config_regions": pd.read_csv(outs[2]),
            "modes_params": json.loads((tmp / "modes.json").read_text())["parameters"],
            "curves_params": json.loads((tmp / "curves.json").read_text())["parameters"]}
    return _stages[g.name]


@pytest.mark.parametrize("s", SCALES)
def test_curves_and_modes_do_not_depend_on_the_unit(tmp_path_factory, paper, paper_derived, s):
    k = Fraction(s)
    gs = scaled_geometry(paper, s)
    ref = stages(paper, RHO1, paper_derived, tmp_path_factory.mktemp("unscaled"))
    got = stages(gs, RHO1 * k, derived(gs), tmp_path_factory.mktemp(f"x{s}"))
    assert got["curves_summary"]["branches"] == ref["curves_summary"]["branches"]
    assert got["curves_summary"]["points"] == ref["curves_summary"]["points"]
    assert [Fraction(x) for x in got["modes_params"]["box"]] == \
        [Fraction(x) * k for x in ref["modes_params"]["box"]]
    assert Fraction(got["curves_params"]["tolerance"]) == \
        Fraction(ref["curves_params"]["tolerance"]) * k
    for key in ("alpha_deg", "theta1_deg"):
        assert np.allclose(got["curves"][key], ref["curves"][key], rtol=0, atol=1e-9)
    for key in ("rho2", "rho3"):
        assert np.allclose(got["curves"][key] / float(k), ref["curves"][key], rtol=1e-9,
                           atol=1e-9)
        assert np.allclose(got["modes"][key] / float(k), ref["modes"][key], rtol=1e-9,
                           atol=0)
    assert (got["modes"]["modes"].to_numpy() == ref["modes"]["modes"].to_numpy()).all()
    for table in ("regions", "config_regions"):
        cols = ["modes", "pixels"]
        assert got[table][cols].equals(ref[table][cols])
    assert got["modes_summary"] == ref["modes_summary"]


@pytest.mark.parametrize("s", FLOAT_SCALES)
def test_float_counts_do_not_depend_on_the_unit(paper, paper_derived, s):
    k = Fraction(s)
    gs = scaled_geometry(paper, s)
    r = np.linspace(1.0, 49.0, 60)
    R2, R3 = np.meshgrid(r, r)
    ref = modes.count_modes_float(paper_derived.DK, paper, RHO1, R2, R3)
    got = modes.count_modes_float(derived(gs).DK, gs, RHO1 * k, R2 * float(k), R3 * float(k))
    assert {2, 4, 6} <= set(np.unique(ref))
    assert (got == ref).mean() > 0.999       # a point on the curve may round either way


@pytest.mark.parametrize("s", FLOAT_SCALES)
def test_certified_counts_do_not_depend_on_the_unit(paper, s):
    k = Fraction(s)
    gs = scaled_geometry(paper, s)
    rng = np.random.default_rng(4)
    seen = set()
    for r2, r3 in rng.integers(0, 5000, size=(25, 2)):
        r2, r3 = Fraction(int(r2), 100), Fraction(int(r3), 100)
        try:
            n = count_assembly_modes(paper, RHO1, r2, r3)
        except CertificationError:
            continue
        seen.add(n)
        assert count_assembly_modes(gs, RHO1 * k, r2 * k, r3 * k) == n
    assert len(seen) >= 2

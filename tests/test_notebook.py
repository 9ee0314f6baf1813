"""The notebook API (issue 17): the same stages called in process, so its tables and figures
are the workflow's artifacts byte for byte; inputs checked as the config checks them."""
from __future__ import annotations

import subprocess
import sys
from fractions import Fraction

import pandas as pd
import pytest

import rpr3alg
from rpr3alg.core.errors import ConfigError, GeometryError
from rpr3alg.plot import save
from rpr3alg.workflow.provenance import copy_workflow

from .helpers import SECOND


def test_repr_and_checks():
    m = rpr3alg.Manipulator.from_text("second", **SECOND)
    assert repr(m) == ("Manipulator('second', A2x=3, A3x=1.1, A3y=2.7, d1=1.3, d2=0.9, "
                       "d3=0.4)")
    assert "not computed yet" in repr(m.slice("5"))
    with pytest.raises(GeometryError, match="geometries.bad.d1"):
        rpr3alg.Manipulator.from_text("bad", **{**SECOND, "d1": "-1"})
    with pytest.raises(ConfigError, match="binary float"):
        m.slice(14.98)
    with pytest.raises(ConfigError, match="method"):
        m.slice("5", method="fastest")


@pytest.mark.workflow
def test_tables_and_figures_are_the_workflows(tmp_path):
    """The second manipulator at rho1 = 5 through Snakemake and through the API: cusps,
    curves, regions and the joint figure, byte for byte."""
    w = copy_workflow(tmp_path / "wf")
    (w / "c.yaml").write_text("geometries:\n  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, "
                              "d2: 0.9, d3: 0.4}\nslices:\n  - {geometry: second, rho1: 5}\n"
                              "trajectories: []\nconnect: []\n")
    p = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", "--configfile",
                        "c.yaml"], cwd=w, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    m = rpr3alg.Manipulator.from_text("second", workdir=tmp_path / "api", **SECOND)
    s = m.slice("5")
    d = w / "results/second/rho1_5"
    assert s.cusps.equals(pd.read_csv(d / "cusps.csv"))
    assert s.curves.equals(pd.read_csv(d / "curves.csv"))
    assert len(s.regions) == len(pd.read_csv(d / "regions.csv"))
    api = tmp_path / "api/results/second/rho1_5"
    for name in ("cusps.csv", "curves.csv", "regions.csv", "modes.csv", "joint.png"):
        if name == "joint.png":
            s.plot()                            # the figure is drawn, not only read
            s._run("figures")
        assert (api / name).read_bytes() == (d / name).read_bytes(), name
    # the figure plot() returns is the one the figures stage saves
    save(s.plot(), tmp_path / "again")
    assert (tmp_path / "again.png").read_bytes() == (d / "joint.png").read_bytes()
    assert s.complete == "proved" and "complete by proof" in repr(s)


def test_modes_and_connectivity_at_a_point():
    m = rpr3alg.Manipulator.from_text("second", **SECOND)
    s = m.slice("5")
    modes = s.modes_at("5.491", "2.518")
    assert len(modes) == 4 and set(modes.det_sign) == {"+", "-"}
    c = s.connectivity("5.491", "2.518")
    assert set(c.connected) <= {"yes", "no"}
    for (i, j), table in c.attrs["motions"].items():
        assert table["rho2"].iloc[0] == pytest.approx(5.491)
        assert table["rho3"].iloc[-1] == pytest.approx(2.518)
    assert sum(c.connected == "yes") == len(c.attrs["motions"]) >= 1


def test_critical_values_from_the_api_equal_the_stage_function():
    from rpr3alg.sweeps.critical import critical_values
    m = rpr3alg.Manipulator.from_text("second", **SECOND)
    frame = m.critical_values("0.05", "5")
    crit, *_ = critical_values(m.geometry, Fraction(1, 20), Fraction(5))
    assert len(frame) == len(crit)
    assert list(frame.cusps_before) == [c.before for c in crit]
    assert frame.attrs["complete"] == "proved for every rho1 of the range"


def test_sweep_and_explorer_from_the_api():
    """The sweep of the API against slices of the API (two routes: Q with rho1 symbolic, and a
    resultant per slice), its critical values and verdict, and the explorer page."""
    m = rpr3alg.Manipulator.from_text("second", **SECOND)
    sweep = m.sweep("0.5", "5", "0.5")
    assert [Fraction(x) for x in sweep.rho1] == [Fraction(k, 2) for k in range(1, 11)]
    for k in (0, 4, 9):
        r = sweep.rho1.iloc[k]
        assert len(m.slice(r, method="kernel", digits=30).cusps) == sweep.cusps.iloc[k], r
    assert sweep.attrs["complete"] == "proved for every rho1 of the range"
    assert len(sweep.attrs["cusps"]) == sweep.cusps.sum()
    html = m.explorer().read_text()
    assert '"sweep_slices":10' in html
    # another range reruns what depends on it (not the files of the first)
    other = m.critical_values("1", "2")
    assert other.attrs["complete"] == "proved for every rho1 of the range"

"""The notebook API: the same stages called in process, so its tables and figures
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
    with pytest.raises(ConfigError, match="binary float"):
        m.slice(14.98)
    with pytest.raises(ConfigError, match="'fastest' must be one of paper, kernel"):
        m.slice("5", route="fastest")
    # its older name, still accepted; the error names the spelling used, as the config's do
    with pytest.raises(ConfigError, match="argument method of .* = 'fastest' must be one of"):
        m.slice("5", method="fastest")
    assert m.slice("5", method="kernel").method == "kernel"


def test_errors_name_the_arguments_of_the_call_not_config_keys(tmp_path):
    """The notebook's errors speak of the call's arguments (``argument d1 of
    Manipulator.from_text(...)``), keep the error's class, value and rule, and leave the
    workflow's own errors (config keys) as they are."""
    from rpr3alg.core.geometry import Geometry
    m = rpr3alg.Manipulator.from_text("second", workdir=tmp_path / "w", **SECOND)
    refused = [
        (lambda: rpr3alg.Manipulator.from_text("bad", **{**SECOND, "d1": "-1"}), GeometryError,
         "d1", "argument d1 of Manipulator.from_text(...) = '-1' must be a positive length"),
        (lambda: rpr3alg.Manipulator.from_text("bad", **{**SECOND, "d3": 0.4}), ConfigError,
         "d3", "argument d3 of Manipulator.from_text(...) = 0.4 must be given as decimal text"),
        (lambda: rpr3alg.Manipulator.from_text("bad", **{**SECOND, "d4": "1"}), GeometryError,
         "d4", "argument d4 of Manipulator.from_text(...) = '1' is not a geometry parameter"),
        (lambda: rpr3alg.Manipulator.from_text("bad", A2x="3"), GeometryError, "A3x",
         "Manipulator.from_text(...) lacks the argument(s) A3x, A3y, d1, d2, d3 (given: A2x;"),
        (lambda: rpr3alg.Manipulator("paper"), ConfigError, "geometry",
         "argument geometry of Manipulator(...) = 'paper' must be a"),
        (lambda: m.slice(14.98), ConfigError, "rho1",
         "argument rho1 of Manipulator.slice(...) = 14.98 must be given as decimal text"),
        (lambda: m.sweep("1", "2", "0"), ConfigError, "step",
         "argument step of Manipulator.sweep(...) = '0' must be positive"),
        (lambda: m.critical_values("2", "1"), ConfigError, "start",
         "argument start of Manipulator.critical_values(...) = '2' must be below stop"),
        (lambda: m.slice("5").modes_at("-1", "2"), ConfigError, "rho2",
         "argument rho2 of Slice.modes_at(...) = '-1'"),
        (lambda: m.slice("5").connectivity("2", "2", limits=["3", "1"]), ConfigError, "limits",
         "argument limits of Slice.connectivity(...) = ['3', '1'] must be [rho_min, rho_max]"),
        (lambda: m.joint_limits(stroke="common", start=3, stop=2), ConfigError, "stop",
         "argument stop of Manipulator.joint_limits(...)"),
    ]
    for call, kind, key, words in refused:
        with pytest.raises(kind) as err:
            call()
        assert err.value.key.startswith(key) and str(err.value).startswith(words), str(err.value)
        assert "config key" not in str(err.value)
    # the workflow's errors are its own: config keys
    with pytest.raises(GeometryError, match="config key 'geometries.bad.d1' = '-1' must be a "
                                            "positive length"):
        Geometry.from_text("bad", {**SECOND, "d1": "-1"})


def test_workdir_and_its_older_name_root(tmp_path):
    """``workdir`` names the folder; ``root`` is still accepted, with a FutureWarning, as an
    argument and as the attribute; both at once are refused."""
    with pytest.warns(FutureWarning, match="root= is deprecated"):
        m = rpr3alg.Manipulator.from_text("second", root=tmp_path / "a", **SECOND)
    assert m.workdir == tmp_path / "a"
    with pytest.warns(FutureWarning, match="named workdir"):
        assert m.root == m.workdir
    with pytest.warns(FutureWarning):
        assert rpr3alg.Manipulator(m.geometry, root=tmp_path / "b").workdir == tmp_path / "b"
    with pytest.raises(ConfigError) as err:
        rpr3alg.Manipulator(m.geometry, tmp_path / "c", root=tmp_path / "d")
    assert err.value.key == "root" and "give workdir only" in str(err.value)
    assert not (tmp_path / "c").exists() and not (tmp_path / "d").exists()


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
    # the figure plot() returns is the one the figures stage saves, out of pyplot's figures
    import matplotlib.pyplot as plt
    fig = s.plot()
    assert fig.number not in plt.get_fignums() and s.plot_cspace().axes
    assert plt.get_fignums() == []
    save(fig, tmp_path / "again")
    assert (tmp_path / "again.png").read_bytes() == (d / "joint.png").read_bytes()
    assert s.complete == "proved" and "complete by proof" in repr(s)
    # a Manipulator on the workflow's own folder reads what its sidecars vouch for
    before = _stamps(w / "results")
    on_w = rpr3alg.Manipulator.from_text("second", workdir=w, **SECOND).slice("5")
    assert on_w.cusps.equals(s.cusps) and on_w.regions.equals(s.regions)
    assert on_w.artifacts("figures")["joint_png"].read_bytes() == (d / "joint.png").read_bytes()
    assert _stamps(w / "results") == before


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
    # numbers as numbers, the exact text beside: each float the nearest to its exact value
    assert frame.rho1_lo.dtype == float and frame.rho1_hi.dtype == float
    for lo, hi, lo_text, hi_text in zip(frame.rho1_lo, frame.rho1_hi, frame.rho1_lo_text,
                                        frame.rho1_hi_text):
        assert Fraction(lo_text) < Fraction(hi_text)
        assert (lo, hi) == (float(Fraction(lo_text)), float(Fraction(hi_text)))
    assert "rho1_lo_text" not in repr(frame).splitlines()[0]    # shown: the floats


def test_sweep_and_explorer_from_the_api(tmp_path):
    """The sweep of the API against slices of the API (two routes: Q with rho1 symbolic, and a
    resultant per slice), its critical values and verdict, and the explorer page, with bars
    rather than log lines; a second process on the same workdir reads them all back."""
    m = rpr3alg.Manipulator.from_text("second", workdir=tmp_path / "w", **SECOND)
    sweep = m.sweep("0.5", "5", "0.5")
    assert [Fraction(x) for x in sweep.rho1_text] == [Fraction(k, 2) for k in range(1, 11)]
    assert sweep.rho1.dtype == float and list(sweep.rho1) == [k / 2 for k in range(1, 11)]
    for k in (0, 4, 9):
        r = sweep.rho1_text.iloc[k]
        assert len(m.slice(r, route="kernel", digits=30).cusps) == sweep.cusps.iloc[k], r
    assert sweep.attrs["complete"] == "proved for every rho1 of the range"
    assert len(sweep.attrs["cusps"]) == sweep.cusps.sum()
    cusps = sweep.attrs["cusps"]
    assert list(cusps.rho1) == [float(Fraction(t)) for t in cusps.rho1_text]
    # another range reruns what depends on it (not the files of the first)
    other = m.critical_values("1", "2")
    assert other.attrs["complete"] == "proved for every rho1 of the range"
    html = m.explorer().read_text()      # the sweep's range again: its critical values
    assert '"sweep_slices":10' in html
    # the stages' lines are in m.log, not printed (a bar is drawn instead)
    assert any(line.startswith("explorer: ") for line in m.log)
    # a new process: the same tables, nothing made again (no file rewritten)
    before = _stamps(tmp_path / "w")
    code = ("import sys, rpr3alg; from tests.helpers import SECOND\n"
            "m = rpr3alg.Manipulator.from_text('second', workdir=sys.argv[1], **SECOND)\n"
            "s = m.sweep('0.5', '5', '0.5')\n"
            "print(s.to_csv(), s.attrs['critical'].to_csv(), s.attrs['cusps'].to_csv(),\n"
            "      m.critical_values('0.5', '5').to_csv(), m.explorer(), sep='@')")
    p = subprocess.run([sys.executable, "-c", code, str(tmp_path / "w")], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    crit = sweep.attrs["critical"].to_csv()
    assert p.stdout.split("@")[:4] == [sweep.to_csv(), crit, cusps.to_csv(), crit]
    assert _stamps(tmp_path / "w") == before and p.stderr == ""


# --- the workflow's guarantees on the notebook's path --------------------------------

import json  # noqa: E402
from decimal import Decimal  # noqa: E402

import numpy as np  # noqa: E402

from rpr3alg.core.artifacts import check_input  # noqa: E402
from rpr3alg.core.errors import ArtifactError  # noqa: E402
from rpr3alg.steps.pipeline import analyse_slice  # noqa: E402

from .helpers import ROOT, stage_command  # noqa: E402

OTHER = {**SECOND, "A2x": "3.1"}          # another geometry, to be given the same name


def _files(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


def _stamps(folder):
    """Each file's inode and modification time: a file a stage wrote again (atomically, by
    rename) changes both."""
    return {p: (p.stat().st_ino, p.stat().st_mtime_ns) for p in folder.rglob("*") if p.is_file()}


# a slice computed in one process, asked for in another (as a new kernel asks)
COMPUTE = """import sys, time, rpr3alg
from tests.helpers import SECOND
m = rpr3alg.Manipulator.from_text("second", workdir=sys.argv[1], **SECOND)
started = time.perf_counter()
s = m.slice("2.5", digits=30)
cusps, complete = s.cusps, s.complete
took = time.perf_counter() - started
print(took, complete, cusps.to_csv(), sep="@")
"""


def test_a_new_process_reads_a_computed_slice_back_from_the_workdir(tmp_path):
    """A slice computed by one process is read back by a second on the same workdir: the same
    tables, in under half a second for the call (the second process's own clock, imports left
    out), nothing made again; a sidecar that no longer vouches for its files (written by
    another version) has its stage run again, and only it: its outputs are the same bytes, so
    the stages after it are still vouched for."""
    w = tmp_path / "w"

    def run():
        p = subprocess.run([sys.executable, "-c", COMPUTE, str(w)], cwd=ROOT,
                           capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, p.stderr[-2000:]
        took, complete, table = p.stdout.split("@")
        return float(took), complete, table[:-1]        # print's own newline

    _, complete, first = run()
    before = _stamps(w)
    took, again, second = run()
    assert second == first and again == complete == "proved"
    assert took < 0.5, f"the second process took {took:.2f} s to read the slice back"
    assert _stamps(w) == before                           # nothing made again
    # a sidecar of another version: its stage runs again (the same bytes), the others do not
    roots = w / "results/second/rho1_2.5/roots.json"
    doc = json.loads(roots.read_text())
    doc["versions"]["rpr3alg"] = "0.0.0"
    roots.write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    before = _stamps(w)
    m = rpr3alg.Manipulator.from_text("second", workdir=w, **SECOND)
    assert m.slice("2.5", digits=30).cusps.to_csv() == first
    after = _stamps(w)
    changed = sorted(str(p.relative_to(w)) for p in after if after[p] != before.get(p))
    assert changed == ["results/second/rho1_2.5/roots.csv", "results/second/rho1_2.5/roots.json"]
    assert json.loads(roots.read_text())["versions"]["rpr3alg"] != "0.0.0"


def test_bad_arguments_are_refused_before_any_work_naming_the_argument(tmp_path):
    """Names are folder names (no ``..``), ranges are checked before any work (no vacuous
    proof left on disk), ``explorer()`` before ``sweep()`` says so; nothing is written."""
    w = tmp_path / "a" / "w"
    refused = [
        (lambda: rpr3alg.Manipulator.from_text("../../escape", workdir=w, **SECOND), "name",
         "letters (ASCII), digits"),
        (lambda: rpr3alg.Manipulator.from_text("studies", workdir=w, **SECOND), "name",
         "reserved"),
    ]
    m = rpr3alg.Manipulator.from_text("second", workdir=w, **SECOND)
    refused += [
        (lambda: m.critical_values("50", "0.05"), "start", "must be below stop (0.05)"),
        (lambda: m.critical_values(Fraction(50), "0.05"), "start", "= '50' must be below"),
        (lambda: m.sweep("2", "2.0", "0.5"), "start", "start = stop is a single slice"),
        (lambda: m.sweep("1", "2", "0"), "step", "must be positive"),
        (lambda: m.sweep("0", "2", "1"), "start", "positive leg length"),
        (lambda: m.sweep("1", "2", 0.5), "step", "binary float"),
        (lambda: m.slice("5", digits="1e2"), "digits", "float literal"),
        (lambda: m.slice(Fraction(1, 3)), "rho1", "no finite decimal expansion"),
        (lambda: m.slice(np.float64(14.98)), "rho1",
         "exactly 4216495151125627/281474976710656"),
        (lambda: m.slice("5").artifacts("trajectory"), "stage", "not a stage of a slice"),
    ]
    for call, key, words in refused:
        with pytest.raises(ConfigError) as err:
            call()
        assert err.value.key == key and words in str(err.value), str(err.value)
    with pytest.raises(ArtifactError, match=r"run sweep\(\) first"):
        m.explorer()
    assert _files(tmp_path) == []


def test_exact_numbers_of_every_python_type_are_accepted():
    """``Decimal`` and numpy integers are exact, as decimal text, ``int`` and ``Fraction``:
    one slice, one folder; only binary floats are refused."""
    m = rpr3alg.Manipulator.from_text("second", **SECOND)
    spellings = [Decimal("14.98"), Decimal("1.498E+1"), Fraction(749, 50), "14.980"]
    assert {(m.slice(x).rho1, m.slice(x).text) for x in spellings} == {(Fraction(749, 50),
                                                                         "14.98")}
    for x in (np.int64(17), np.int32(17), np.uint16(17), 17, Decimal(17)):
        s = m.slice(x, digits=np.int64(40))
        assert (s.rho1, s.text, s.digits) == (17, "17", 40)
    with pytest.raises(ConfigError, match="binary float"):
        m.slice(np.float32(17))


def test_a_results_folder_belongs_to_one_geometry(tmp_path):
    """Two manipulators named ``second`` in one workdir: the second is refused (the folder's
    derive record is the first's), on every call, as check-config refuses the same folder;
    the first keeps its own cusps. A Manipulator of the same geometry but other parameters
    does not hand the first its files."""
    w = tmp_path / "w"
    first = rpr3alg.Manipulator.from_text("second", workdir=w, **SECOND)
    s = first.slice("2.5", digits=30)
    cusps = s.cusps
    assert len(cusps) == len(analyse_slice(first.geometry, Fraction(5, 2), digits=30).cusps)
    other = rpr3alg.Manipulator.from_text("second", workdir=w, **OTHER)
    for call in (lambda: other.slice("2.5", digits=30).cusps,
                 lambda: other.critical_values("1", "2")):
        with pytest.raises(ConfigError) as err:
            call()
        assert err.value.key == "name" and "A2x = 3 there, 3.1 here" in str(err.value)
    from rpr3alg.workflow.config import check_config_files
    cfg = tmp_path / "c.yaml"
    cfg.write_text("geometries:\n  second: {A2x: 3.1, A3x: 1.1, A3y: 2.7, d1: 1.3, d2: 0.9, "
                   "d3: 0.4}\nslices: []\n")
    with pytest.raises(ConfigError, match="A2x = 3 there, 3.1 here"):
        check_config_files([cfg], None, w / "results")
    assert s.cusps.equals(cusps) and first.slice("2.5", digits=30).cusps.equals(cusps)
    # the same geometry at another precision, in the same folder: each gets its own files
    again = rpr3alg.Manipulator.from_text("second", workdir=w, **SECOND)
    assert again.slice("2.5", digits=40).complete == "proved"
    side = w / "results/second/rho1_2.5/cusps.json"
    assert json.loads(side.read_text())["parameters"]["precision_digits"] == 40
    assert s.cusps.equals(cusps)
    assert json.loads(side.read_text())["parameters"]["precision_digits"] == 30
    # checked on every call: a folder whose record is gone holds results of no known geometry
    (w / "results/second/derive/derive.json").unlink()
    with pytest.raises(ConfigError, match="no record of their geometry"):
        s.cusps


def test_a_damaged_artifact_is_refused_as_the_stage_commands_refuse_it(tmp_path):
    """A digit flipped in ``Q.poly``: the next stage is refused with the stage commands' own
    message (not a CertificationError advising more digits), nothing is made from it; the file
    deleted, the API makes it again."""
    m = rpr3alg.Manipulator.from_text("second", workdir=tmp_path / "w", **SECOND)
    s = m.slice("2.5", digits=30)
    Q = s.artifacts("factor")["Q"]
    lines = Q.read_text().splitlines(keepends=True)
    k = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    j = next(i for i, c in enumerate(lines[k]) if c in "12345678")
    lines[k] = lines[k][:j] + str(int(lines[k][j]) + 1) + lines[k][j + 1:]
    Q.write_text("".join(lines))
    with pytest.raises(ArtifactError) as err:
        s.cusps
    with pytest.raises(ArtifactError) as direct:
        check_input(Q)
    assert str(err.value) == str(direct.value) and "does not match its sidecar" in str(err.value)
    assert not (Q.parent / "roots.csv").exists()
    geometry = json.dumps({"name": "second", **SECOND})
    p = subprocess.run(stage_command("roots", tmp_path / "cmd", Q=Q, geometry=geometry,
                                     digits=30, method="paper"),
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and f"rpr3alg roots: error: {err.value}" in p.stderr, p.stderr
    Q.unlink()
    assert len(s.cusps) == len(analyse_slice(m.geometry, Fraction(5, 2), digits=30).cusps)
    assert check_input(Q) == Q


def test_joint_limits_from_the_api_are_the_stages_and_the_librarys(tmp_path):
    """``m.joint_limits(...)`` runs the joint_limits stage on one entry: its row is the
    library's answer (a second call of :func:`singularity_free_cube`), the figure is written,
    bad arguments are refused naming the API's argument before any work."""
    from rpr3alg.design.joint_limits import singularity_free_cube
    m = rpr3alg.Manipulator.from_text("second", tmp_path, **SECOND)
    row = m.joint_limits(5, "1.5", "1.2")
    direct = singularity_free_cube(m.geometry, ("5", "1.5", "1.2"))
    assert list(row["entry"]) == [1] and row["shape"][0] == "cube"
    assert Fraction(row["r_lo_exact"][0]) == direct.r_lo and row["modes"][0] == direct.modes
    # numbers as numbers, the exact text beside
    assert row["r_lo"][0] == pytest.approx(float(direct.r_lo), rel=1e-8)
    assert row.attrs["png"].is_file() and row.attrs["answer"]["witnesses"]
    # its sidecar vouches for its files as every other stage's does (geometry record included)
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "verify", str(tmp_path / "results")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    for kwargs, key in ((dict(stroke="common", start=3, stop=2), "stop"),
                        (dict(rho1=5, rho2=1.5, rho3=1.2), "rho2"),
                        (dict(rho1=5, rho2="1.5"), "joint_limits")):
        with pytest.raises(ConfigError) as err:
            m.joint_limits(**kwargs)
        assert err.value.key == key, str(err.value)

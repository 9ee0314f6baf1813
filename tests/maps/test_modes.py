"""Assembly modes over the slice: certified regions, raster, and the change by 2 across curves."""
import random
from fractions import Fraction

import numpy as np
import pytest

from rpr3alg.steps.direct_kinematics import count_assembly_modes
from rpr3alg.core.errors import CertificationError
from rpr3alg.maps.modes import cspace_raster, joint_raster

from ..helpers import scaled_geometry, stage_outputs

_cache = {}


def raster(g, rho1, d, traced):
    key = (g.name, rho1)
    if key not in _cache:
        tab = traced(g, rho1)
        _cache[key] = (joint_raster(d.DK, g, Fraction(rho1), (0, 50, 0, 50), 201,
                                    tab[["rho2", "rho3"]].to_numpy()), tab)
    return _cache[key]


def test_regions_of_2_4_and_6_modes_at_14_98(paper, paper_derived, traced):
    (r2, r3, modes, labels, regions), _ = raster(paper, "14.98", paper_derived, traced)
    assert {2, 4, 6} <= {r.modes for r in regions}
    assert set(np.unique(modes)) <= {0, 2, 4, 6}


def test_only_0_and_2_modes_at_0_05(paper, paper_derived, traced):
    (r2, r3, modes, labels, regions), _ = raster(paper, "0.05", paper_derived, traced)
    assert set(np.unique(modes)) == {0, 2}
    assert {r.modes for r in regions} <= {0, 2}


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_raster_agrees_with_independent_solves(paper, paper_derived, traced, rho1):
    (r2, r3, modes, labels, regions), _ = raster(paper, rho1, paper_derived, traced)
    rng = random.Random(5)
    checked = 0
    while checked < 60:
        i, j = rng.randrange(201), rng.randrange(201)
        try:
            n = count_assembly_modes(paper, Fraction(rho1), Fraction(j, 4), Fraction(i, 4))
        except CertificationError:
            continue            # on the singular curve itself
        assert modes[i, j] == n, (j / 4, i / 4)
        checked += 1


@pytest.mark.parametrize("rho1", ["14.98", "27"])
def test_crossing_a_branch_changes_the_count_by_two(analysed, paper, paper_derived, traced, rho1):
    _, tab = raster(paper, rho1, paper_derived, traced)
    xy = tab[["rho2", "rho3"]].to_numpy()
    cusps = np.array([[float(c.rho2.mid()), float(c.rho3.mid())]
                      for c in analysed(paper, rho1, "kernel", 30).cusps])
    eps = 0.01
    checked = 0
    for k in range(5, len(xy) - 5, max(1, len(xy) // 60)):
        if tab.iloc[k - 5]["branch"] != tab.iloc[k + 5]["branch"]:
            continue
        p = xy[k]
        if len(cusps) and np.hypot(*(cusps - p).T).min() < 0.5:
            continue
        tangent = xy[k + 1] - xy[k - 1]
        normal = np.array([-tangent[1], tangent[0]]) / np.linalg.norm(tangent)
        others = np.r_[0:max(0, k - 20), min(len(xy), k + 20):len(xy)]
        if np.hypot(*(xy[others] - p).T).min() < 5 * eps:
            continue             # near a crossing of two branches
        counts = []
        for s in (1, -1):
            q = p + s * eps * normal
            try:
                counts.append(count_assembly_modes(paper, Fraction(rho1),
                                                   Fraction(f"{q[0]:.10f}"),
                                                   Fraction(f"{q[1]:.10f}")))
            except CertificationError:
                break
        if len(counts) == 2:
            assert abs(counts[0] - counts[1]) == 2, (p, counts)
            checked += 1
    assert checked >= 30


def test_configuration_regions_carry_certified_labels(paper, paper_derived, traced):
    _, tab = raster(paper, "17", paper_derived, traced)
    ang, modes, labels, regions = cspace_raster(paper_derived.DK, paper, Fraction(17), 91,
                                                tab[["alpha_deg", "theta1_deg"]].to_numpy())
    assert {r.modes for r in regions} == {2, 4, 6}   # the numbers of Fig. 3
    assert all(r.modes == r.float_count for r in regions)


# --- no hang, bounded memory, defaults that follow the slice -----------------------

_NO_CURVE_SCRIPT = r"""
import json, sys
from fractions import Fraction
from rpr3alg.maps.curves import curves_table, trace_singular_curve
from rpr3alg.core.geometry import Geometry
from rpr3alg.maps.modes import joint_raster
from rpr3alg.steps.pipeline import derived
g = Geometry.from_text("paper", json.loads(sys.argv[1]))
d = derived(g)
rho1 = Fraction(100)
tab = curves_table(trace_singular_curve(d.F1, g, rho1), g, rho1)
r2, r3, modes, labels, regions = joint_raster(d.DK, g, rho1, (0, 50, 0, 50), 41,
                                              tab[["rho2", "rho3"]].to_numpy())
print(json.dumps({"regions": [[r.modes, r.pixels] for r in regions],
                  "labels": sorted(set(labels.ravel().tolist())),
                  "modes": sorted(set(modes.ravel().tolist())),
                  "curve_rho2_min": float(tab["rho2"].min()),
                  "curve_rho3_min": float(tab["rho3"].min())}))
"""


def _limited_run(args, timeout=120, memory=4_000_000_000):
    """Run python with ``args`` in a subprocess under a memory cap and a timeout (a hang or a
    runaway allocation fails the test instead of eating the machine)."""
    import os
    import resource
    import subprocess
    import sys

    from ..helpers import ROOT as root

    def cap():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    env = dict(os.environ, PYTHONPATH=str(root))
    try:
        return subprocess.run([sys.executable, *args], capture_output=True, text=True,
                              timeout=timeout, preexec_fn=cap, cwd=root, env=env)
    except subprocess.TimeoutExpired:
        pytest.fail(f"did not end within {timeout} s")


def test_slice_without_curve_in_the_box_is_one_certified_region(paper):
    """rho1 = 100: the curve lies beyond rho2, rho3 = 50; the whole box is one region (this
    used to erode forever and grow without bound)."""
    import json

    from ..helpers import PAPER
    res = _limited_run(["-c", _NO_CURVE_SCRIPT, json.dumps(PAPER)])
    assert res.returncode == 0, res.stderr[-2000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert min(out["curve_rho2_min"], out["curve_rho3_min"]) > 50     # the premise
    assert len(out["regions"]) == 1 and out["regions"][0][1] == 41 * 41
    assert out["labels"] == [0]
    # the certified label is the count anywhere in the box (independent solves)
    rng = random.Random(3)
    for _ in range(5):
        r2, r3 = Fraction(rng.randrange(1, 5000), 100), Fraction(rng.randrange(1, 5000), 100)
        assert count_assembly_modes(paper, Fraction(100), r2, r3) == out["regions"][0][0]
    assert out["modes"] == [out["regions"][0][0]]


def _brute_distance(labels):
    """L1 distance to the nearest pixel of another label or outside the raster, by brute
    force (independent of the sweeps)."""
    ny, nx = labels.shape
    out = np.zeros((ny, nx), dtype=int)
    for i in range(ny):
        for j in range(nx):
            if labels[i, j] < 0:
                continue
            best = min(i + 1, j + 1, ny - i, nx - j)      # leave the raster
            for a in range(ny):
                for b in range(nx):
                    if labels[a, b] != labels[i, j]:
                        best = min(best, abs(a - i) + abs(b - j))
            out[i, j] = best
    return out


def test_distance_inside_is_the_l1_distance_to_the_outside():
    from rpr3alg.maps.modes import distance_inside, label_regions
    rng = np.random.default_rng(7)
    for shape in ((9, 13), (12, 7)):
        values = (rng.random(shape) < 0.25).astype(int)
        values[3:6, 2:9 if shape[1] > 9 else 6] = 2
        labels = label_regions(values, min_pixels=1)
        assert (distance_inside(labels) == _brute_distance(labels)).all()


def test_interior_points_are_interior_also_at_the_raster_edge():
    """A region touching the raster's edges: the raster's outside is not the region, so its
    most interior point is its middle (not a pixel on the raster's edge)."""
    from rpr3alg.maps.modes import interior_points
    mask = np.zeros((21, 40), dtype=bool)
    mask[:, :20] = True                                   # the left half, on three edges
    i, j = interior_points(mask)[0]
    assert min(i + 1, 21 - i, j + 1, 20 - j) == 10        # as far from the outside as can be
    assert interior_points(np.ones((1, 1), dtype=bool)) == [(0, 0)]
    full = interior_points(np.ones((31, 31), dtype=bool))
    assert full[0] == (15, 15) and len(full) <= 3 * 16     # a few per depth, not every pixel


def _flood_fill(values, boundary):
    """Reference labelling: breadth-first search in raster order."""
    from collections import deque
    ny, nx = values.shape
    labels = -np.ones((ny, nx), dtype=int)
    n = 0
    for i0 in range(ny):
        for j0 in range(nx):
            if boundary[i0, j0] or labels[i0, j0] >= 0:
                continue
            labels[i0, j0] = n
            q = deque([(i0, j0)])
            while q:
                i, j = q.popleft()
                for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
                    if (0 <= a < ny and 0 <= b < nx and not boundary[a, b]
                            and labels[a, b] < 0 and values[a, b] == values[i, j]):
                        labels[a, b] = n
                        q.append((a, b))
            n += 1
    return labels


def test_label_regions_agrees_with_a_flood_fill():
    from rpr3alg.maps.modes import label_regions
    rng = np.random.default_rng(11)
    for _ in range(20):
        shape = tuple(rng.integers(1, 30, size=2))
        values = rng.integers(0, 3, size=shape) * 2
        boundary = rng.random(shape) < 0.2
        ref = _flood_fill(values, boundary)
        assert (label_regions(values, boundary, min_pixels=1) == ref).all()
        # small components dropped, the others renumbered in order
        got = label_regions(values, boundary, min_pixels=3)
        sizes = np.bincount(ref[ref >= 0]) if (ref >= 0).any() else np.array([])
        big = [k for k, s in enumerate(sizes) if s >= 3]
        expect = np.where(np.isin(ref, big), np.searchsorted(big, np.maximum(ref, 0)), -1)
        assert (got == expect).all()


def test_float_counts_use_bounded_memory(paper, paper_derived):
    """250 000 points: the companion matrices of all points at once took 72 MB; in batches
    the peak stays a few MB, with the same counts."""
    import tracemalloc

    from rpr3alg.maps.modes import count_modes_float
    r = np.linspace(0.5, 49.5, 500)
    R2, R3 = np.meshgrid(r, r)
    small = count_modes_float(paper_derived.DK, paper, Fraction(17), R2[::10, ::10],
                              R3[::10, ::10])
    tracemalloc.start()
    try:
        counts = count_modes_float(paper_derived.DK, paper, Fraction(17), R2, R3)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 40e6, peak
    assert (counts[::10, ::10] == small).all() and {0, 2, 4, 6} >= set(np.unique(counts))


def test_default_box_holds_the_reach_of_the_slice(paper, second):
    """Every configuration of the slice (sampled) maps into the box, and the box is not much
    larger than what is reached; bounds are short decimals."""
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.maps.modes import default_box
    base = Geometry.from_text("base1500", {"A2x": "1500", "A3x": "300", "A3y": "1200",
                                           "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    rng = np.random.default_rng(2)
    al, th = rng.uniform(-np.pi, np.pi, (2, 200_000))
    for g, rho1 in ((paper, "14.98"), (paper, "17"), (paper, "0.05"), (paper, "100"),
                    (second, "5"), (base, "1000")):
        box = default_box(g, Fraction(rho1))
        lo2, hi2, lo3, hi3 = (float(x) for x in box)
        # independent geometry: the platform's corners from its sides
        d1, d2, d3 = (float(getattr(g, k)) for k in ("d1", "d2", "d3"))
        p = (d1 ** 2 + d3 ** 2 - d2 ** 2) / (2 * d1)
        h = np.sqrt(d3 ** 2 - p ** 2)
        b1 = float(rho1) * np.array([np.cos(th), np.sin(th)])
        b2 = b1 + d1 * np.array([np.cos(al), np.sin(al)])
        b3 = b1 + np.array([p * np.cos(al) - h * np.sin(al), p * np.sin(al) + h * np.cos(al)])
        r2 = np.hypot(b2[0] - float(g.A2x), b2[1])
        r3 = np.hypot(b3[0] - float(g.A3x), b3[1] - float(g.A3y))
        w = max(hi2 - lo2, hi3 - lo3)
        assert lo2 <= r2.min() and r2.max() <= hi2 and lo3 <= r3.min() and r3.max() <= hi3
        assert hi2 - r2.max() < 0.2 * w and hi3 - r3.max() < 0.2 * w, (rho1, box)
        assert (lo2 == 0 or r2.min() - lo2 < 0.2 * w) and (lo3 == 0 or r3.min() - lo3 < 0.2 * w)
        for x in box:                      # readable: a few significant digits
            assert len(str(x.numerator).strip("0")) <= 4 and x.denominator in (1, 2, 4, 5, 10,
                                                                                 20, 25, 50, 100)


@pytest.mark.parametrize("s", ["1e-30", "1e6"])
def test_default_box_and_tolerance_scale_with_the_lengths(paper, s):
    from rpr3alg.maps.curves import default_tolerance, step_cap
    from rpr3alg.maps.modes import default_box
    gs, k = scaled_geometry(paper, s), Fraction(s)
    for rho1 in (Fraction("14.98"), Fraction(17), Fraction(27)):
        box = default_box(paper, rho1)
        assert default_box(gs, rho1 * k) == tuple(x * k for x in box)
        tol = default_tolerance(paper, rho1)
        assert default_tolerance(gs, rho1 * k) == tol * k
        assert step_cap(gs, rho1 * k, tol * k) == step_cap(paper, rho1, tol)


def test_default_tolerance_is_a_thousandth_of_the_box(paper, second):
    from rpr3alg.maps.curves import default_tolerance
    from rpr3alg.maps.modes import default_box
    for g, rho1 in ((paper, "14.98"), (paper, "17"), (paper, "0.05"), (second, "5")):
        tol = default_tolerance(g, Fraction(rho1))
        lo2, hi2, lo3, hi3 = default_box(g, Fraction(rho1))
        ratio = tol / (max(hi2 - lo2, hi3 - lo3) / 1000)
        assert Fraction(2, 3) <= ratio <= Fraction(3, 2)
        lead = tol
        while lead < 1:
            lead *= 10
        while lead >= 10:
            lead /= 10
        assert lead.denominator == 1          # one significant digit
    # the paper's figures keep the tolerance they were drawn with
    assert default_tolerance(paper, Fraction("14.98")) == default_tolerance(paper, 17) == \
        Fraction("0.05")


def test_modes_run_records_the_box_it_used(tmp_path, paper, paper_derived, traced):
    import json

    import pandas as pd

    from rpr3alg.core.artifacts import write_poly, write_table
    from rpr3alg.maps.modes import default_box
    from rpr3alg.maps.modes import run as modes_run
    write_table(tmp_path / "curves.csv", traced(paper, "14.98"))
    write_poly(tmp_path / "DK.poly", "DK", paper_derived.DK, "direct kinematics")
    files = stage_outputs("modes", tmp_path)
    outs = [files[n] for n in ("modes", "regions", "config_regions", "config_modes")]
    args = dict(DK=str(tmp_path / "DK.poly"), curves=str(tmp_path / "curves.csv"), geometry=paper,
                rho1=Fraction("14.98"), **files)
    modes_run(**args, raster={"box": None, "resolution": 81, "config_resolution": 31})
    side = json.loads((tmp_path / "modes.json").read_text())["parameters"]
    box = default_box(paper, Fraction("14.98"))
    assert [Fraction(x) for x in side["box"]] == list(box)
    assert side["box_source"] == "default (reach of the slice)"
    table = pd.read_csv(outs[0])
    assert (table["rho2"].min(), table["rho2"].max()) == (float(box[0]), float(box[1]))
    assert (table["rho3"].min(), table["rho3"].max()) == (float(box[2]), float(box[3]))
    regions = pd.read_csv(outs[1])
    assert {2, 4, 6} <= set(regions["modes"])          # as with the box [0, 50, 0, 50]
    modes_run(**args, raster={"box": ("1", "40", "2.5", "45"), "resolution": 41,
                              "config_resolution": 31})   # a user's box still wins
    side = json.loads((tmp_path / "modes.json").read_text())["parameters"]
    assert side["box"] == ["1", "40", "2.5", "45"] and side["box_source"] == "config"
    assert pd.read_csv(outs[0])["rho3"].min() == 2.5


def test_a_slice_far_from_0_is_rastered_in_offsets(tmp_path, paper, paper_derived):
    """At rho1 = 1e20 the slice's box is 70 units wide at 1e20 from 0, a point in
    double precision: modes.csv had 40,401 rows all "1e+20, 1e+20, 0". The raster is now
    computed in offsets from the box's origin (the sextic expanded about it exactly): its rows
    are apart, and its counts are those of independent certified solves at the exact grid
    points, wherever the 3 x 3 pixels around agree (away from the curve)."""
    import json

    import pandas as pd

    from rpr3alg.core.artifacts import write_poly, write_table
    from rpr3alg.core.scale import default_box
    from rpr3alg.maps.curves import curves_table, trace_singular_curve
    from rpr3alg.maps.modes import run as modes_run
    rho1 = Fraction("1e20")
    write_table(tmp_path / "curves.csv",
                curves_table(trace_singular_curve(paper_derived.F1, paper, rho1), paper, rho1))
    write_poly(tmp_path / "DK.poly", "DK", paper_derived.DK, "direct kinematics")
    files = stage_outputs("modes", tmp_path)
    n = 61
    modes_run(DK=str(tmp_path / "DK.poly"), curves=str(tmp_path / "curves.csv"),
              geometry=paper, rho1=rho1, **files,
              raster={"box": None, "resolution": n, "config_resolution": 41})
    table = pd.read_csv(files["modes"])
    assert len(table) == n * n
    assert len(table.drop_duplicates(["rho2_offset", "rho3_offset"])) == n * n
    from rpr3alg.core.scale import joint_origin
    summary = json.loads((tmp_path / "modes.json").read_text())["summary"]
    origin = joint_origin(paper, rho1)
    assert summary["offsets_from"] == [str(origin[0]), str(origin[1])]
    assert summary["curve_in_box"] and len(set(table["modes"])) > 1
    lo2, hi2, lo3, hi3 = default_box(paper, rho1)
    grid = table.pivot(index="rho3_offset", columns="rho2_offset", values="modes").to_numpy()
    rng = random.Random(3)
    checked = 0
    while checked < 12:
        i, j = rng.randrange(1, n - 1), rng.randrange(1, n - 1)
        if len(set(grid[i - 1:i + 2, j - 1:j + 2].ravel())) > 1:
            continue                                     # near the curve
        r2, r3 = lo2 + j * (hi2 - lo2) / (n - 1), lo3 + i * (hi3 - lo3) / (n - 1)
        assert count_assembly_modes(paper, rho1, r2, r3) == grid[i, j], (j, i)
        checked += 1

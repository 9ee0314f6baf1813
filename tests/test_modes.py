"""Assembly modes over the slice: certified regions, raster, and the change by 2 across curves."""
import random
from fractions import Fraction

import numpy as np
import pytest

from rpr3alg.direct_kinematics import count_assembly_modes
from rpr3alg.errors import CertificationError
from rpr3alg.modes import config_raster, joint_raster

from .test_curves import traced

_cache = {}


def raster(g, rho1, d):
    key = (g.name, rho1)
    if key not in _cache:
        tab = traced(g, rho1)
        _cache[key] = (joint_raster(d.DK, g, Fraction(rho1), (0, 50, 0, 50), 201,
                                    tab[["rho2", "rho3"]].to_numpy()), tab)
    return _cache[key]


def test_regions_of_2_4_and_6_modes_at_14_98(paper, paper_derived):
    (r2, r3, modes, labels, regions), _ = raster(paper, "14.98", paper_derived)
    assert {2, 4, 6} <= {r.modes for r in regions}
    assert set(np.unique(modes)) <= {0, 2, 4, 6}


def test_only_0_and_2_modes_at_0_05(paper, paper_derived):
    (r2, r3, modes, labels, regions), _ = raster(paper, "0.05", paper_derived)
    assert set(np.unique(modes)) == {0, 2}
    assert {r.modes for r in regions} <= {0, 2}


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_raster_agrees_with_independent_solves(paper, paper_derived, rho1):
    (r2, r3, modes, labels, regions), _ = raster(paper, rho1, paper_derived)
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
def test_crossing_a_branch_changes_the_count_by_two(analysed, paper, paper_derived, rho1):
    _, tab = raster(paper, rho1, paper_derived)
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


def test_configuration_regions_carry_certified_labels(paper, paper_derived):
    _, tab = raster(paper, "17", paper_derived)
    ang, modes, labels, regions = config_raster(paper_derived.DK, paper, Fraction(17), 91,
                                                tab[["alpha_deg", "theta1_deg"]].to_numpy())
    assert {r.modes for r in regions} == {2, 4, 6}   # the numbers of Fig. 3
    assert all(r.modes == r.float_count for r in regions)

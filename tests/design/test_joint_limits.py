"""Joint limits without singularity, checked from outside the engine: the kinematics
rewritten here in numpy and mpmath (not :mod:`rpr3alg.maps.cells`), the singular curves of
many slices sampled densely, the witnesses' signs recomputed, the assembly modes counted by an
independent sweep of the direct kinematics, and the answers compared across scales."""
from __future__ import annotations

import math
import random
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from rpr3alg.core.errors import ConfigError
from rpr3alg.core.exact import canonical_decimal
from rpr3alg.core.geometry import Geometry
from rpr3alg.design.joint_limits import (common_stroke, default_stroke_range,
                                         singularity_free_box, singularity_free_cube)
from rpr3alg.steps.direct_kinematics import count_assembly_modes

from ..helpers import PAPER, SECOND, scaled_geometry


def random_design(seed: int = 29) -> dict[str, str]:
    """A random manipulator (two decimals a length), its platform a proper triangle."""
    rng = random.Random(seed)
    while True:
        v = {"A2x": rng.uniform(5, 15), "A3x": rng.uniform(-3, 8), "A3y": rng.uniform(4, 12),
             "d1": rng.uniform(3, 10), "d2": rng.uniform(3, 10), "d3": rng.uniform(3, 10)}
        d1, d2, d3 = v["d1"], v["d2"], v["d3"]
        if d1 + d2 > 1.2 * d3 and d1 + d3 > 1.2 * d2 and d2 + d3 > 1.2 * d1:
            return {k: f"{x:.2f}" for k, x in v.items()}


GEOMETRIES = {"paper": PAPER, "second": SECOND, "random": random_design()}
# the leg lengths allowed for the strokes: the default range for the paper's manipulator (its
# stroke ends at it), narrower ones about the inner optima of the others (the same optimum,
# fewer centres to exclude: the tests stay short)
RANGES = {"paper": {}, "second": {"rho_min": "1", "rho_max": "3"},
          "random": {"rho_min": "7", "rho_max": "11"}}
_results: dict = {}


def geometry(name: str) -> Geometry:
    return Geometry.from_text(name, GEOMETRIES[name])


def result(kind: str, name: str, *args, **kw):
    """The engine's answers, computed once for the module."""
    key = (kind, name, args, tuple(sorted(kw.items())))
    if key not in _results:
        f = {"cube": singularity_free_cube, "box": singularity_free_box,
             "stroke": common_stroke}[kind]
        _results[key] = f(geometry(name), *args, **kw)
    return _results[key]


# --- the kinematics, independently ------------------------------------------------------------

def _shape(g: Geometry) -> tuple[float, ...]:
    """``A2x, A3x, A3y, d1, p, h``: ``B3 = B1 + R(alpha) (p, h)``, ``p, h`` from the sides."""
    d1, d2, d3 = float(g.d1), float(g.d2), float(g.d3)
    p = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1)
    return float(g.A2x), float(g.A3x), float(g.A3y), d1, p, math.sqrt(max(d3 * d3 - p * p, 0))


def kinematics(g: Geometry, r, a, t):
    """``rho2, rho3`` and the sign-carrying determinant ``d(rho2^2, rho3^2)/d(alpha, theta1)``
    at configurations ``(rho1, alpha, theta1)`` (numpy arrays; ``B1 = rho1 (cos theta1,
    sin theta1)``, ``B2 = B1 + d1 (cos alpha, sin alpha)``)."""
    a2x, a3x, a3y, d1, p, h = _shape(g)
    ca, sa, ct, st = np.cos(a), np.sin(a), np.cos(t), np.sin(t)
    b1x, b1y = r * ct, r * st
    u2x, u2y = b1x + d1 * ca - a2x, b1y + d1 * sa              # B2 - A2
    u3x, u3y = b1x + p * ca - h * sa - a3x, b1y + p * sa + h * ca - a3y
    dtx, dty = -r * st, r * ct                                   # dB1/dtheta1
    d2a = 2 * (u2x * (-d1 * sa) + u2y * (d1 * ca))
    d2t = 2 * (u2x * dtx + u2y * dty)
    d3a = 2 * (u3x * (-p * sa - h * ca) + u3y * (p * ca - h * sa))
    d3t = 2 * (u3x * dtx + u3y * dty)
    return np.hypot(u2x, u2y), np.hypot(u3x, u3y), d2a * d3t - d2t * d3a


def mp_kinematics(g: Geometry, r: Fraction, a: Fraction, t: Fraction):
    """The same at one exact configuration in mpmath (60 digits): ``(rho, det)``."""
    with mpmath.workdps(60):
        q = {k: mpmath.mpf(v.numerator) / v.denominator for k, v in g.values().items()}
        r, a, t = (mpmath.mpf(x.numerator) / x.denominator for x in (r, a, t))
        p = (q["d1"] ** 2 + q["d3"] ** 2 - q["d2"] ** 2) / (2 * q["d1"])
        h = mpmath.sqrt(max(q["d3"] ** 2 - p ** 2, 0))
        ca, sa, ct, st = mpmath.cos(a), mpmath.sin(a), mpmath.cos(t), mpmath.sin(t)
        u2 = (r * ct + q["d1"] * ca - q["A2x"], r * st + q["d1"] * sa)
        u3 = (r * ct + p * ca - h * sa - q["A3x"], r * st + p * sa + h * ca - q["A3y"])
        dt = (-r * st, r * ct)
        d2a = 2 * (u2[0] * (-q["d1"] * sa) + u2[1] * q["d1"] * ca)
        d2t = 2 * (u2[0] * dt[0] + u2[1] * dt[1])
        d3a = 2 * (u3[0] * (-p * sa - h * ca) + u3[1] * (p * ca - h * sa))
        d3t = 2 * (u3[0] * dt[0] + u3[1] * dt[1])
        rho = (r, mpmath.sqrt(u2[0] ** 2 + u2[1] ** 2), mpmath.sqrt(u3[0] ** 2 + u3[1] ** 2))
        return rho, d2a * d3t - d2t * d3a


def singular_crossings(g: Geometry, rho1s, n: int = 512):
    """The grid edges of the torus (``n x n``, slices ``rho1s``) where the determinant changes
    sign: the least and the largest joint values at their two ends (``(m, 3)`` arrays; a
    singular point on the edge has its joint values between, up to the edge's curvature) and
    the ends themselves (``(m, 3)`` configurations ``(rho1, alpha, theta1)``)."""
    ang = np.linspace(-math.pi, math.pi, n, endpoint=False)
    A, T = np.meshgrid(ang, ang, indexing="ij")
    lows, highs, ps, qs = [], [], [], []
    for r in rho1s:
        rho2, rho3, D = kinematics(g, np.full_like(A, r), A, T)
        for ax in (0, 1):
            D1, r2, r3, A1, T1 = (np.roll(x, -1, axis=ax) for x in (D, rho2, rho3, A, T))
            ch = np.sign(D) * np.sign(D1) < 0
            k = int(ch.sum())
            lows.append(np.stack([np.full(k, r), np.minimum(rho2, r2)[ch],
                                  np.minimum(rho3, r3)[ch]], 1))
            highs.append(np.stack([np.full(k, r), np.maximum(rho2, r2)[ch],
                                   np.maximum(rho3, r3)[ch]], 1))
            ps.append(np.stack([np.full(k, r), A[ch], T[ch]], 1))
            q = np.stack([np.full(k, r), A1[ch], T1[ch]], 1)
            q[:, 1:] = np.where(q[:, 1:] < ps[-1][:, 1:] - math.pi, q[:, 1:] + 2 * math.pi,
                                q[:, 1:])          # the seam: the short way round
            qs.append(q)
    return (np.concatenate(lows), np.concatenate(highs), np.concatenate(ps),
            np.concatenate(qs))


def singular_points(g: Geometry, P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """The joint values of the zeros of the determinant on the segments ``[P_i, Q_i]``
    (opposite signs at the ends), by bisection in floats (50 halvings)."""
    lo, hi = np.zeros(len(P)), np.ones(len(P))
    s0 = np.sign(kinematics(g, P[:, 0], P[:, 1], P[:, 2])[2])
    for _ in range(50):
        mid = (lo + hi) / 2
        X = P + mid[:, None] * (Q - P)
        same = np.sign(kinematics(g, X[:, 0], X[:, 1], X[:, 2])[2]) == s0
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    X = P + ((lo + hi) / 2)[:, None] * (Q - P)
    rho2, rho3, _ = kinematics(g, X[:, 0], X[:, 1], X[:, 2])
    return np.stack([X[:, 0], rho2, rho3], 1)


def modes_by_sweep(g: Geometry, rho, n: int = 40000) -> int:
    """The number of assembly modes at the joint point ``rho``, by a sweep of ``theta1``: ``B2``
    on both circles (``|B2 - B1| = d1``, ``|B2 - A2| = rho2``) gives two branches of
    ``alpha``, closed into loops where the circles stop meeting; each sign change of
    ``|B3 - A3|^2 - rho3^2`` along a loop is one assembly mode (simple roots: the point is
    regular)."""
    a2x, a3x, a3y, d1, p, h = _shape(g)
    r1, r2, r3 = (float(x) for x in rho)
    t = np.linspace(-math.pi, math.pi, n, endpoint=False)
    wx, wy = r1 * np.cos(t) - a2x, r1 * np.sin(t)            # B1 - A2
    D = np.hypot(wx, wy)
    c = (r2 * r2 - D * D - d1 * d1) / (2 * d1 * D)            # cos(alpha - phi)
    ok = np.abs(c) <= 1
    phi, dev = np.arctan2(wy, wx), np.arccos(np.clip(c, -1, 1))

    def f(alpha):
        x = r1 * np.cos(t) + p * np.cos(alpha) - h * np.sin(alpha) - a3x
        y = r1 * np.sin(t) + p * np.sin(alpha) + h * np.cos(alpha) - a3y
        return x * x + y * y - r3 * r3

    fp, fm = f(phi + dev), f(phi - dev)

    def changes(seq):
        s = np.sign(seq)
        return int(np.sum(s != np.roll(s, -1)))

    if ok.all():
        return changes(fp) + changes(fm)
    if not ok.any():
        return 0
    start = int(np.argmin(ok))                 # a theta where the circles do not meet
    order = np.roll(np.arange(n), -start)
    total, run = 0, []
    for i in list(order) + [order[0]]:
        if ok[i]:
            run.append(i)
        elif run:
            total += changes(np.concatenate([fp[run], fm[run][::-1]]))
            run = []
    return total


# --- the checks ----------------------------------------------------------------------------------

def fine_crossings(g: Geometry, P: np.ndarray, step: float, k: int = 48):
    """Sign changes of the determinant on fine grids (``k + 1`` points a side) of the torus
    cells about the configurations ``P`` (``2 step`` wide, on their slices): the ends of the
    fine edges where it changes sign."""
    u = np.linspace(-step, step, k + 1)
    A = P[:, 1][:, None, None] + u[None, :, None] + 0 * u[None, None, :]
    T = P[:, 2][:, None, None] + 0 * u[None, :, None] + u[None, None, :]
    R = np.broadcast_to(P[:, 0][:, None, None], A.shape)
    D = kinematics(g, R, A, T)[2]
    ps, qs = [], []
    for ax in (1, 2):
        sl0 = [slice(None)] * 3
        sl1 = [slice(None)] * 3
        sl0[ax], sl1[ax] = slice(0, k), slice(1, k + 1)
        sl0, sl1 = tuple(sl0), tuple(sl1)
        ch = np.sign(D[sl0]) * np.sign(D[sl1]) < 0
        ps.append(np.stack([R[sl0][ch], A[sl0][ch], T[sl0][ch]], 1))
        qs.append(np.stack([R[sl1][ch], A[sl1][ch], T[sl1][ch]], 1))
    return np.concatenate(ps), np.concatenate(qs)


def assert_free(g: Geometry, lower, upper, extra_rho1=(), slices: int = 16) -> None:
    """No singular point on slices through the box lies inside it (shrunk by a millionth of
    its smallest half-width): the sign changes of the determinant on a grid of the torus, the
    cells whose edges come near the box searched again on fine grids, the zeros located by
    bisection; while some lie just outside (the box is tight, the sampling sees the
    surface)."""
    lo, hi = np.array([float(x) for x in lower]), np.array([float(x) for x in upper])
    half = float(np.min(hi - lo)) / 2
    # slices across the box, near its rho1 faces (a surface touching a face or a corner is
    # met there first), and at ``extra_rho1``
    nearf = half * np.array([1e-3, 1e-2, 3e-2, 1e-1])
    rho1s = (list(np.linspace(lo[0], hi[0], slices)) + list(lo[0] + nearf)
             + list(hi[0] - nearf) + [float(x) for x in extra_rho1])
    n = 512
    cl, ch, P, Q = singular_crossings(g, rho1s, n)
    reach = np.all((ch > lo - 0.1 * half) & (cl < hi + 0.1 * half), axis=1)
    assert reach.any(), "no singular point near the box: the sampling cannot see the surface"
    fp, fq = fine_crossings(g, P[reach], 2 * math.pi / n)
    pts = singular_points(g, np.concatenate([P[reach], fp]), np.concatenate([Q[reach], fq]))
    m = 1e-6 * half
    inside = np.all((pts > lo + m) & (pts < hi - m), axis=1)
    assert not inside.any(), f"singular points inside the box: {pts[inside][:3]}"
    dist = np.max(np.maximum(lo - pts, pts - hi), axis=1)       # > 0 outside
    assert np.min(dist) < 0.02 * half, "the box is not tight: no singular point near a face"


def assert_witness(g: Geometry, w, centre, r_lo, r_hi) -> None:
    """The witness's determinant has opposite signs at its exact ends (recomputed in mpmath),
    and its joint values lie at L-infinity distance between ``r_lo`` and ``r_hi`` of
    ``centre`` (nearer than ``r_lo`` would contradict the free cube)."""
    assert w.kind == "singular" and w.ends is not None
    signs, dists = [], []
    for e in w.ends:
        rho, det = mp_kinematics(g, *e)
        assert abs(det) > mpmath.mpf(10) ** -40
        signs.append(1 if det > 0 else -1)
        assert all(x > 0 for x in rho)
        dists.append(max(abs(float(x) - float(c)) for x, c in zip(rho, centre)))
    assert signs[0] == -signs[1]
    assert list(signs) == list(w.signs)
    slack = 1e-8 * float(r_hi)
    assert all(float(r_lo) - slack <= d <= float(r_hi) + slack for d in dists), dists


def interior_points(lower, upper, k: int, seed: int = 7):
    rng = random.Random(seed)
    return [tuple(lo + (hi - lo) * Fraction(rng.randint(1, 999), 1000)
                  for lo, hi in zip(lower, upper)) for _ in range(k)]


def assert_modes(g: Geometry, res, k: int = 6, certified: int = 1) -> None:
    """Random interior points of the box have the stated number of modes, by the sweep (all)
    and the certified direct kinematics (the first ``certified``)."""
    pts = interior_points(res.lower, res.upper, k)
    assert [modes_by_sweep(g, x) for x in pts] == [res.modes] * k
    for x in pts[:certified]:
        assert count_assembly_modes(g, *x) == res.modes


def assert_bounds(res, tol: float = 1e-6) -> None:
    assert 0 < res.r_lo <= res.r_hi <= res.r_lo * (1 + Fraction(tol)) * (1 + Fraction(1, 10**12))


# the cube -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("name,c", [("paper", "20"), ("second", "1.8"), ("random", "9.2577")])
def test_cube_is_free_tight_and_has_its_modes(name, c):
    g = geometry(name)
    res = result("cube", name, (c, c, c))
    assert_bounds(res)
    assert res.modes >= 2 and res.optimum == "global"
    assert all(hi - lo == 2 * res.r_lo for lo, hi in zip(res.lower, res.upper))
    w = res.witnesses[0]
    assert_witness(g, w, res.centre, res.r_lo, res.r_hi)
    assert_free(g, res.lower, res.upper, extra_rho1=[w.ends[0][0]])
    assert_modes(g, res)


def test_paper_cube_at_20_meets_the_diagonal_crossing():
    """The diagonal ``rho1 = rho2 = rho3`` crosses the surface below 20 (the modes change
    there): a second route to the half-width, by bisection on the diagonal with the sweep's
    mode counts, agrees with ``r`` to the sampling's precision."""
    g = geometry("paper")
    res = result("cube", "paper", ("20", "20", "20"))
    lo, hi = 18.0, 20.0
    m20 = modes_by_sweep(g, (20, 20, 20))
    assert modes_by_sweep(g, (lo, lo, lo)) != m20
    for _ in range(30):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if modes_by_sweep(g, (mid, mid, mid)) != m20 else (lo, mid)
    # the crossing bounds the half-width from above; the witness lies on the diagonal there
    assert float(res.r_hi) <= 20 - lo + 1e-6
    assert abs(float(res.r_lo) - (20 - hi)) < 1e-5


@pytest.mark.parametrize("s", ["1e-3", "1e3"])
def test_cube_scaled_is_the_same_answer_scaled(s):
    base = result("cube", "paper", ("20", "20", "20"))
    g = scaled_geometry(geometry("paper"), s)
    c = canonical_decimal(Fraction(20) * Fraction(s))
    res = singularity_free_cube(g, (c, c, c))
    k = Fraction(s)
    assert (res.r_lo, res.r_hi) == (base.r_lo * k, base.r_hi * k)
    assert res.lower == tuple(x * k for x in base.lower) and res.modes == base.modes
    assert res.witnesses[0].ends[0][1:] == base.witnesses[0].ends[0][1:]


# the box ------------------------------------------------------------------------------------------

def test_box_contains_the_cube_is_free_and_every_face_touches():
    g = geometry("paper")
    cube = result("cube", "paper", ("20", "20", "20"))
    res = result("box", "paper", ("20", "20", "20"))
    assert res.optimum == "local"
    assert all(lo <= cl and ch <= hi for lo, hi, cl, ch in
               zip(res.lower, res.upper, cube.lower, cube.upper))
    assert res.volume > cube.volume
    faces = res.proof["faces"]
    assert sorted(f["face"] for f in faces) == sorted(f"{n}{s}" for n in
                                                      ("rho1", "rho2", "rho3") for s in "-+")
    r = float(cube.r_lo)
    for f in faces:                   # each face within the tolerance of a singular point
        push = res.proof["runs"][f["run"]]["upper_bound"]
        assert f["witness"] is not None
        assert float(Fraction(f["gap"])) <= 1e-6 * max(r, push) * 1.01
    for w in res.witnesses:           # no witness inside the box: each is on its faces
        rho, det = mp_kinematics(g, *w.ends[0])
        rho2, det2 = mp_kinematics(g, *w.ends[1])
        assert det * det2 < 0
        assert not all(float(lo) + 1e-9 < float(x) < float(hi) - 1e-9
                       for x, lo, hi in zip(rho, res.lower, res.upper))
    assert_free(g, res.lower, res.upper, extra_rho1=[w.ends[0][0] for w in res.witnesses])
    assert_modes(g, res)


# the common stroke --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["paper", "second", "random"])
def test_common_stroke_is_free_has_modes_and_is_tight(name):
    g = geometry(name)
    res = result("stroke", name, **RANGES[name])
    assert_bounds(res)
    assert res.modes >= 2 and res.shape == "stroke"
    assert len(set(res.lower)) == 1 and len(set(res.upper)) == 1
    lo, hi = res.lower[0], res.upper[0]
    assert hi - lo == 2 * res.r_lo and lo > 0
    assert_free(g, res.lower, res.upper,
                extra_rho1=[w.ends[0][0] for w in res.witnesses if w.ends is not None])
    assert_modes(g, res)
    # the pins: certified singular points, none in the free cube about the centre
    for w in res.witnesses:
        assert_witness(g, w, res.centre, res.r_lo, math.inf)


def test_paper_stroke_against_cubes_on_the_diagonal():
    """A second route to the stroke's optimality: a free cube centred at ``(t, t, t)`` with
    modes holds strokes of half-width ``min(r(t), t - rho_min, rho_max - t)`` and no wider
    (its witness), so at every centre that bound, from proved cubes, stays within
    ``[.., r_hi]``; at the stroke's centre it reaches ``r_lo``."""
    g = geometry("paper")
    res = result("stroke", "paper")
    b = default_stroke_range(g)[1]
    assert b == 42                                  # twice |A1A3| ... rounded up
    c = res.centre[0]
    for t in (c, c - res.r_lo / 100, c + res.r_lo / 1000, Fraction(30), Fraction(36)):
        t = Fraction(f"{float(t):.12g}")
        cube = singularity_free_cube(g, (t, t, t))
        if cube.modes < 2:
            continue
        assert min(cube.r_lo, b - t) <= res.r_hi
        if t == Fraction(f"{float(c):.12g}"):
            assert min(cube.r_hi, b - t) >= res.r_lo


@pytest.mark.parametrize("s", ["1e-3", "1e3"])
def test_stroke_scaled_is_the_same_answer_scaled(s):
    """The random design scaled (and its range): the same stroke, its bounds and endpoints
    exactly scaled."""
    base = result("stroke", "random", **RANGES["random"])
    k = Fraction(s)
    rng = {key: canonical_decimal(Fraction(v) * k) for key, v in RANGES["random"].items()}
    res = common_stroke(scaled_geometry(geometry("random"), s), **rng)
    assert (res.r_lo, res.r_hi, res.modes) == (base.r_lo * k, base.r_hi * k, base.modes)
    assert res.lower == tuple(x * k for x in base.lower)
    assert res.upper == tuple(x * k for x in base.upper)


def test_stroke_limited_by_the_range_says_so():
    res = result("stroke", "paper")
    assert "rho_max" in res.note
    # within the tolerance in width; in place, as far as the flat distance allows
    assert 0 <= 42 - res.upper[0] <= Fraction(1, 10 ** 4)
    inner = result("stroke", "second", **RANGES["second"])
    assert "rho_max" not in inner.note and "rho_min" not in inner.note


# degenerate cases and bad input -------------------------------------------------------------------

def test_centre_on_the_surface_gets_half_width_zero():
    g = geometry("paper")
    w = result("cube", "paper", ("20", "20", "20")).witnesses[0]
    on = tuple(f"{float(x.mid()):.15g}" for x in w.rho)
    for f in (singularity_free_cube, singularity_free_box):
        res = f(g, on)
        assert res.r_lo == 0 and res.modes == 0 and res.lower == res.upper
        assert "singularity surface" in res.note
        assert res.r_hi < Fraction(1, 10 ** 6)


def test_centre_outside_the_workspace_has_no_mode():
    g = geometry("paper")
    res = singularity_free_cube(g, ("1", "1", "1"))
    assert res.modes == 0 and "outside the workspace" in res.note
    assert 0 < res.r_lo < 1                          # the cube stays in rho > 0
    assert modes_by_sweep(g, (1, 1, 1)) == 0
    box = singularity_free_box(g, ("1", "1", "1"))
    assert box.modes == 0 and "outside the workspace" in box.note


def test_stroke_without_workspace_in_range_says_so():
    res = common_stroke(geometry("paper"), rho_max="5")
    assert res.r_lo == 0 and res.modes == 0 and "no common stroke" in res.note


@pytest.mark.parametrize("point,key", [(("0", "20", "20"), "centre.rho1"),
                                       (("20", "-2", "20"), "centre.rho2"),
                                       (("20", "20", "abc"), "centre.rho3"),
                                       (("20", "20"), "centre"), ("20", "centre")])
def test_bad_centre_names_the_argument(point, key):
    with pytest.raises(ConfigError) as e:
        singularity_free_cube(geometry("paper"), point)
    assert key in str(e.value)


@pytest.mark.parametrize("kw,key", [({"rho_min": "-1"}, "rho_min"), ({"rho_max": "0"}, "rho_max"),
                                    ({"rho_min": "30", "rho_max": "20"}, "rho_min"),
                                    ({"tolerance": "0"}, "tolerance"),
                                    ({"tolerance": "x"}, "tolerance"),
                                    ({"max_cubes": "0"}, "max_cubes")])
def test_bad_stroke_arguments_name_the_key(kw, key):
    with pytest.raises(ConfigError) as e:
        common_stroke(geometry("paper"), **kw)
    assert key in str(e.value)


def test_not_a_geometry_is_refused():
    with pytest.raises(ConfigError) as e:
        common_stroke({"A2x": "1"})
    assert "geometry" in str(e.value)


# --- the stage: its files, their sidecar, the same bytes again ----------------------------------

def test_the_stage_writes_the_answers_and_their_sidecar_byte_identically(tmp_path):
    """``python -m rpr3alg joint_limits`` on a cube and a box of the Fig. 7 geometry: the table's
    rows are the library's answers (exact text), every file is vouched for by the sidecar, and a
    second run in another folder writes the same bytes."""
    import json
    import subprocess

    import pandas as pd

    from rpr3alg.core.artifacts import check_input, read_sidecar

    from ..helpers import ROOT, stage_command

    g = geometry("second")
    entries = [{"shape": "cube", "point": ["5", "1.5", "1.2"], "from": None, "to": None,
                "tolerance": "0.000001"},
               {"shape": "cube", "point": ["1.8", "1.8", "1.8"], "from": None, "to": None,
                "tolerance": "0.0001"}]
    runs = []
    for name in ("a", "b"):
        folder = tmp_path / name
        folder.mkdir()
        geo = json.dumps({"name": "second", **SECOND})
        p = subprocess.run(stage_command("derive", folder, geometry=geo), cwd=ROOT,
                           capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stderr[-2000:]
        dk = folder / "DK.poly"
        p = subprocess.run(stage_command("joint_limits", folder, DK=dk,
                                         geometry=geo, entries=json.dumps(entries)),
                           cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stderr[-2000:]
        assert "joint limits: entry 2 (cube)" in p.stderr
        runs.append(folder)
    table = pd.read_csv(next(runs[0].glob("**/joint_limits.csv")), dtype=str,
                        keep_default_na=False)
    for row, e in zip(table.itertuples(), entries):
        direct = singularity_free_cube(g, tuple(e["point"]), e["tolerance"])
        assert Fraction(row.r_lo_exact) == direct.r_lo and int(row.modes) == direct.modes
        assert Fraction(row.rho2_max_exact) == direct.upper[1]
    side = next(runs[0].glob("**/joint_limits.json"))
    for out in read_sidecar(side)["outputs"]:
        check_input(out)
    files = sorted(p.relative_to(runs[0]) for p in runs[0].rglob("*") if p.is_file()
                   and p.suffix in (".csv", ".png", ".svg", ".pdf"))
    assert files and all((runs[0] / f).read_bytes() == (runs[1] / f).read_bytes() for f in files)

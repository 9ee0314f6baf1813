"""Stage ``modes``: the number of assembly modes (0, 2, 4 or 6) over the joint slice.

A raster of the box ``(rho2, rho3)`` is counted quickly (the real roots of the direct kinematics
sextic for every grid point at once, by companion-matrix eigenvalues in floating point), then split
into its connected regions of equal count. Each region gets its label from one *certified* count
(:func:`rpr3alg.steps.direct_kinematics.count_assembly_modes`, exact leg lengths, ball arithmetic) at
its most interior grid point; the raster takes the certified labels. The same is done in the
configuration coordinates ``(alpha, theta1)``, where a point has the count of its image by (9):
the numbers written in the regions of the paper's Fig. 3.

A region thinner than the raster spacing (near some cusps) is not resolved by the raster.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np
import pandas as pd

from ..core.artifacts import read_poly, write_sidecar, write_table
from ..core.errors import CertificationError, DegenerateError
from ..core.exact import canonical_decimal, fraction_text
from ..core.geometry import Geometry
from ..core.graphs import union_root
from ..core.polys import DK as DK_RING, fmpq
from ..core.scale import (decimals_for, default_box, floor_log10, joint_origin, length_scale,
                          sqrt_bounds)
from ..steps.direct_kinematics import count_assembly_modes, degenerate_sextic_reason
from .curves import joint_coordinates, joint_offsets

BOX_DEFAULT = "default (reach of the slice)"


def _coefficient_table(DKpoly: flint.fmpq_mpoly, h2: Fraction, rho1: Fraction,
                       unit: Fraction) -> np.ndarray:
    """``T[k, e2, e3]`` (floats of order one) with the coefficient of ``a^k`` of the sextic
    proportional to ``sum T[k, e2, e3] U2^e2 U3^e3`` for ``rho_i^2 = unit^2 U_i``: the
    substitution and the normalisation by the largest magnitude are done exactly, so that no
    float under- or overflows whatever the scale of the lengths."""
    P = DKpoly.subs({"R1": fmpq(Fraction(rho1) ** 2)})
    u2 = fmpq(Fraction(unit) ** 2)
    h2q = fmpq(h2)
    degs = [int(d) for d in P.degrees()]
    even: dict[tuple[int, int, int], flint.fmpq] = {}
    odd: dict[tuple[int, int, int], flint.fmpq] = {}
    for exps, c in P.terms():
        ka, kh, _, e2, e3 = (int(e) for e in exps)
        v = c * u2 ** (e2 + e3) * h2q ** (kh // 2)
        d = odd if kh % 2 else even
        d[(ka, e2, e3)] = d.get((ka, e2, e3), flint.fmpq(0)) + v
    return _normalised(even, odd, h2, (7, degs[3] + 1, degs[4] + 1))


def _offset_table(DKpoly: flint.fmpq_mpoly, h2: Fraction, rho1: Fraction,
                  origin: tuple[Fraction, Fraction], unit: Fraction) -> np.ndarray:
    """``T[k, i, j]`` (floats of order one) with the coefficient of ``a^k`` of the sextic
    proportional to ``sum T[k, i, j] X^i Y^j`` for ``rho2 = o2 + unit X``, ``rho3 = o3 + unit Y``:
    the sextic expanded exactly about the ``origin`` (its large terms cancel exactly, not in
    floats), for a slice far from 0 (:func:`far_box`)."""
    P = DKpoly.subs({"R1": fmpq(Fraction(rho1) ** 2)})
    o2, o3, u = (fmpq(Fraction(x)) for x in (*origin, unit))
    h2q = fmpq(h2)
    degs = [int(d) for d in P.degrees()]

    def binomial_row(o, n):         # (o + u X)^n: coefficients of X^i
        return [math.comb(n, i) * o ** (n - i) * u ** i for i in range(n + 1)]
    even: dict[tuple[int, int, int], flint.fmpq] = {}
    odd: dict[tuple[int, int, int], flint.fmpq] = {}
    for exps, c in P.terms():
        ka, kh, _, e2, e3 = (int(e) for e in exps)
        v = c * h2q ** (kh // 2)
        d = odd if kh % 2 else even
        for i, b2 in enumerate(binomial_row(o2, 2 * e2)):
            for j, b3 in enumerate(binomial_row(o3, 2 * e3)):
                d[(ka, i, j)] = d.get((ka, i, j), flint.fmpq(0)) + v * b2 * b3
    return _normalised(even, odd, h2, (7, 2 * degs[3] + 1, 2 * degs[4] + 1))


def _normalised(even: dict, odd: dict, h2: Fraction, shape: tuple) -> np.ndarray:
    """The table ``even + h odd`` (exact coefficients by index) divided exactly by its largest
    magnitude (with a rational upper bound of ``h``, 0 for a flat platform), as floats."""
    hq = sqrt_bounds(Fraction(h2))[1]         # rational upper bound of h (0 for a flat one)
    hqf = fmpq(hq)
    mags = [abs(v) for v in even.values()] + [abs(v) * hqf for v in odd.values()]
    M = max(mags, default=flint.fmpq(0))
    T = np.zeros(shape)
    if M == 0:
        return T
    h_over_hq = math.sqrt(float(Fraction(h2) / hq ** 2)) if hq else 0.0
    for key, v in even.items():
        T[key] += float(Fraction(int((v / M).p), int((v / M).q)))
    for key, v in odd.items():
        w = v * hqf / M
        T[key] += float(Fraction(int(w.p), int(w.q))) * h_over_hq
    return T


def _evaluate_table(T: np.ndarray, U2: np.ndarray, U3: np.ndarray) -> np.ndarray:
    """``sum T[k, e2, e3] U2^e2 U3^e3`` for flat arrays ``U2, U3``: shape ``(7, n)``."""
    P2 = U2[None, :] ** np.arange(T.shape[1])[:, None]
    P3 = U3[None, :] ** np.arange(T.shape[2])[:, None]
    return np.einsum("kab,an,bn->kn", T, P2, P3, optimize=True)


def _sextic_coefficient_arrays(DKpoly: flint.fmpq_mpoly, h2: Fraction, rho1: Fraction,
                               R2: np.ndarray, R3: np.ndarray, unit: Fraction = Fraction(1)
                               ) -> np.ndarray:
    """Coefficients (degree 0..6 in ``a``) of the sextic at every ``(R2, R3)``, the squared leg
    lengths in units of ``unit^2`` (floats, divided by a positive constant: same roots)."""
    T = _coefficient_table(DKpoly, h2, rho1, unit)
    shape = np.shape(R2)
    return _evaluate_table(T, np.ravel(R2).astype(float),
                           np.ravel(R3).astype(float)).reshape((7,) + shape)


CHUNK = 1 << 15      # pixels per batch of companion matrices (a few MB)


def _count_chunk(c: np.ndarray, with_doubt: bool):
    n = c.shape[1]
    lead = c[6]
    scale = np.abs(c).max(axis=0)
    drop = np.abs(lead) < 1e-13 * scale       # a mode at alpha = 180 degrees
    safe = np.where(drop, 1.0, lead)
    comp = np.zeros((n, 6, 6))
    comp[:, 1:, :-1] = np.eye(5)
    comp[:, :, -1] = -(c[:6] / safe).T
    z = np.linalg.eigvals(comp)
    rel = np.abs(z.imag) / np.maximum(1.0, np.abs(z))
    real = rel <= 1e-7
    counts = real.sum(axis=1) + drop
    # real roots come in an even number for the sextic; round odd artefacts down
    even = counts - counts % 2
    if not with_doubt:
        return even, None
    doubt = (((rel > 1e-10) & (rel < 1e-3)).any(axis=1) | (counts % 2 == 1)
             | ((np.abs(lead) < 1e-6 * scale) & ~drop))
    return even, doubt


def count_modes_float(DKpoly: flint.fmpq_mpoly, g: Geometry, rho1: Fraction,
                      rho2: np.ndarray, rho3: np.ndarray, with_doubt: bool = False,
                      unit: Fraction = Fraction(1), chunk: int = CHUNK,
                      origin: tuple[Fraction, Fraction] | None = None):
    """Number of real roots of the sextic at every point (floating point: for rasters); with
    ``with_doubt``, also the mask of points where a root is too near the real axis to tell.

    ``rho2, rho3`` are lengths in multiples of ``unit``; the float work is done in units of the
    slice's :func:`rpr3alg.core.scale.length_scale`, by batches of ``chunk`` points (bounded memory
    at any resolution). With an exact ``origin``, ``rho2, rho3`` are offsets from it (in
    multiples of ``unit``), for a slice far from 0 (:func:`far_box`)."""
    if origin is not None:
        T = _offset_table(DKpoly, g.h2, rho1, origin, unit)
        factor = 1.0
        evaluate_at = lambda x2, x3: _evaluate_table(T, x2, x3)  # noqa: E731
    else:
        s = length_scale(g, rho1)
        T = _coefficient_table(DKpoly, g.h2, rho1, s)
        factor = float(Fraction(unit) / s)
        evaluate_at = lambda x2, x3: _evaluate_table(T, x2 ** 2, x3 ** 2)  # noqa: E731
    shape = np.shape(rho2)
    u2 = np.ravel(rho2).astype(float) * factor
    u3 = np.ravel(rho3).astype(float) * factor
    n = u2.size
    counts = np.zeros(n, dtype=int)
    doubt = np.zeros(n, dtype=bool) if with_doubt else None
    for k in range(0, n, chunk):
        sl = slice(k, min(n, k + chunk))
        c = evaluate_at(u2[sl], u3[sl])
        counts[sl], d = _count_chunk(c, with_doubt)
        if with_doubt:
            doubt[sl] = d
    if not with_doubt:
        return counts.reshape(shape)
    return counts.reshape(shape), doubt.reshape(shape)


def label_regions(values: np.ndarray, boundary: np.ndarray | None = None,
                  min_pixels: int = 3) -> np.ndarray:
    """Connected components (4-neighbours) of equal value outside the ``boundary`` pixels (those
    the singular curve passes through): an integer label per pixel, -1 on the boundary and in
    components smaller than ``min_pixels``. Labels are numbered in the raster order of the
    components' first pixels.

    Runs of equal value along the rows are joined across rows by a union-find, so the cost is
    a few numpy passes plus one step per pair of touching runs.

    >>> label_regions(np.array([[1, 1, 2], [2, 1, 2], [2, 2, 2]]), min_pixels=1)
    array([[0, 0, 1],
           [1, 0, 1],
           [1, 1, 1]])
    """
    ny, nx = values.shape
    free = np.ones((ny, nx), dtype=bool) if boundary is None else ~np.asarray(boundary, bool)
    same_h = free[:, 1:] & free[:, :-1] & (values[:, 1:] == values[:, :-1])
    start = free.copy()
    start[:, 1:] &= ~same_h
    run = np.cumsum(start.ravel()).reshape(ny, nx) - 1     # run index (where free)
    nruns = int(start.sum())
    if nruns == 0:
        return -np.ones((ny, nx), dtype=int)
    link = free[1:, :] & free[:-1, :] & (values[1:, :] == values[:-1, :])
    a = run[:-1, :][link].astype(np.int64)
    b = run[1:, :][link].astype(np.int64)
    pairs = np.unique(a * nruns + b)
    parent = list(range(nruns))
    for a_, b_ in zip((pairs // nruns).tolist(), (pairs % nruns).tolist()):
        ra, rb = union_root(parent, a_), union_root(parent, b_)
        if ra != rb:                       # the smaller run index (earlier pixel) is the root
            if ra < rb:
                parent[rb] = ra
            else:
                parent[ra] = rb
    root = np.array([union_root(parent, r) for r in range(nruns)])
    uniq, comp = np.unique(root, return_inverse=True)      # numbered by first pixel
    current = len(uniq)
    labels = np.where(free, comp.reshape(-1)[np.maximum(run, 0)], -1)
    sizes = np.bincount(labels[labels >= 0], minlength=current)
    small = np.where(sizes < min_pixels)[0]
    if len(small):
        labels[np.isin(labels, small)] = -1
        keep = np.unique(labels[labels >= 0])
        remap = -np.ones(current, dtype=int)
        remap[keep] = np.arange(len(keep))
        labels = np.where(labels >= 0, remap[np.maximum(labels, 0)], -1)
    return labels


def curve_mask(shape: tuple[int, int], rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Pixels the traced curve passes through (given as fractional pixel indices), dilated by
    one pixel: where a floating-point count may be wrong."""
    ny, nx = shape
    mask = np.zeros(shape, dtype=bool)
    rows = np.asarray(rows, dtype=float)
    cols = np.asarray(cols, dtype=float)
    ok = np.isfinite(rows) & np.isfinite(cols)
    ok[ok] &= (rows[ok] > -1) & (rows[ok] < ny) & (cols[ok] > -1) & (cols[ok] < nx)
    i = np.rint(rows[ok]).astype(int)
    j = np.rint(cols[ok]).astype(int)
    ok = (i >= 0) & (i < ny) & (j >= 0) & (j < nx)
    mask[i[ok], j[ok]] = True
    grown = mask.copy()
    grown[1:, :] |= mask[:-1, :]
    grown[:-1, :] |= mask[1:, :]
    grown[:, 1:] |= mask[:, :-1]
    grown[:, :-1] |= mask[:, 1:]
    return grown


def _sweep(same: np.ndarray, start: np.ndarray) -> np.ndarray:
    """``out[0] = start[0]``, ``out[k] = min(start[k], out[k-1] + 1)`` where ``same[k]``
    (``same[k]``: item ``k`` continues the run of item ``k - 1``), along axis 0."""
    out = start.copy()
    for k in range(1, len(out)):
        np.minimum(out[k], np.where(same[k], out[k - 1] + 1, out[k]), out=out[k])
    return out


def distance_inside(labels: np.ndarray) -> np.ndarray:
    """For each labelled pixel (``labels >= 0``), the 4-neighbour (L1) distance to the nearest
    pixel outside its region, the outside of the raster counting as outside: 1 on a region's
    rim, 0 on unlabelled pixels. Exact, in a few vectorised sweeps (memory: a few arrays of the
    raster's size).

    >>> distance_inside(np.zeros((3, 5), dtype=int))
    array([[1, 1, 1, 1, 1],
           [1, 2, 2, 2, 1],
           [1, 1, 1, 1, 1]], dtype=int32)
    """
    inside = labels >= 0
    big = np.int32(labels.shape[0] + labels.shape[1] + 2)

    def starts(same, ins):
        # 0 outside the regions, 1 where the previous item is outside the region (the rim),
        # else "far" (the sweep then counts up from the rim)
        return np.where(ins, np.where(same, big, 1), 0).astype(np.int32)

    same_v = np.zeros(labels.shape, dtype=bool)
    same_v[1:] = inside[1:] & (labels[1:] == labels[:-1])
    down = _sweep(same_v, starts(same_v, inside))
    same_up = np.zeros(labels.shape, dtype=bool)
    same_up[1:] = same_v[1:][::-1]
    up = _sweep(same_up, starts(same_up, inside[::-1]))[::-1]
    vert = np.minimum(down, up)
    # along the rows: the nearest outside pixel is reached by a straight run along the row and
    # then one vertical run (every shortest staircase path to it stays in the region), or by
    # leaving the row's run at one of its ends
    lt, it, vt = labels.T, inside.T, np.ascontiguousarray(vert.T)
    same_h = np.zeros(lt.shape, dtype=bool)
    same_h[1:] = it[1:] & (lt[1:] == lt[:-1])
    left = _sweep(same_h, np.where(it & ~same_h, np.minimum(vt, 1), vt))
    same_r = np.zeros(lt.shape, dtype=bool)
    same_r[1:] = same_h[1:][::-1]
    vr, ir = vt[::-1], it[::-1]
    right = _sweep(same_r, np.where(ir & ~same_r, np.minimum(vr, 1), vr))[::-1]
    return np.ascontiguousarray(np.minimum(left, right).T)


def _most_interior(pixels: np.ndarray, depth: np.ndarray, per_level: int) -> np.ndarray:
    """``pixels`` (flat indices) sorted by decreasing ``depth``: the first ``per_level`` of
    each depth, deepest first."""
    new = np.r_[True, depth[1:] != depth[:-1]]
    pos = np.arange(len(depth))
    rank = pos - np.maximum.accumulate(np.where(new, pos, 0))
    return pixels[rank < per_level]


def region_candidates(labels: np.ndarray, per_level: int = 3) -> list[list[tuple[int, int]]]:
    """For each region ``0 .. labels.max()``, its pixels from the most interior outwards (by
    :func:`distance_inside`), at most ``per_level`` per distance: where to certify a count."""
    n = int(labels.max()) + 1 if labels.size else 0
    if n <= 0:
        return []
    depth = distance_inside(labels).ravel()
    flat = labels.ravel()
    idx = np.flatnonzero(flat >= 0)
    order = idx[np.lexsort((-depth[idx], flat[idx]))]       # stable: raster order in ties
    bounds = np.searchsorted(flat[order], np.arange(n + 1))
    out = []
    for lab in range(n):
        seg = order[bounds[lab]:bounds[lab + 1]]
        picks = _most_interior(seg, depth[seg], per_level)
        out.append([(int(i), int(j)) for i, j in zip(*np.unravel_index(picks, labels.shape))])
    return out


def interior_points(mask: np.ndarray, per_level: int = 3) -> list[tuple[int, int]]:
    """Pixels of ``mask`` from the most interior outwards (L1 distance to the nearest pixel
    outside the mask or the raster), at most ``per_level`` per distance.

    >>> interior_points(np.ones((5, 5), dtype=bool))[:2]
    [(2, 2), (1, 1)]
    """
    labels = np.where(mask, 0, -1)
    return region_candidates(labels, per_level)[0] if mask.any() else []


@dataclass
class Region:
    label: int
    modes: int
    pixels: int
    sample: tuple[Fraction, Fraction]      # certified sample point (rho2, rho3)
    float_count: int
    interior: tuple[int, int] = (0, 0)     # its most interior pixel (row, column)


def certify_regions(g: Geometry, rho1: Fraction, raster: np.ndarray, labels: np.ndarray,
                    point_of) -> list[Region]:
    """Certified count of each region at an interior point; ``point_of(i, j)`` gives the exact
    joint point ``(rho2, rho3)`` of a pixel."""
    regions = []
    sizes = np.bincount(labels[labels >= 0], minlength=int(labels.max()) + 1) \
        if labels.size and labels.max() >= 0 else []
    for lab, candidates in enumerate(region_candidates(labels)):
        fc = int(raster[candidates[0]])
        certified = None
        for i, j in candidates:
            r2, r3 = point_of(i, j)
            try:
                certified = (count_assembly_modes(g, rho1, r2, r3), (r2, r3))
                break
            except CertificationError:
                continue
        if certified is None:
            reason = degenerate_sextic_reason(g, rho1)
            if reason:
                raise DegenerateError(reason)
            raise CertificationError(f"region {lab}: no interior point could be certified")
        regions.append(Region(lab, certified[0], int(sizes[lab]), certified[1], fc,
                              candidates[0]))
    return regions


def _labelled(raster: np.ndarray, labels: np.ndarray, regions: list[Region], doubt: np.ndarray,
              g: Geometry, rho1: Fraction, point_of) -> np.ndarray:
    """Certified labels on the regions; on the curve's pixels the floating-point count, or a
    certified count where the floating-point one is in doubt."""
    lut = np.array([r.modes for r in regions] + [0])
    out = np.where(labels >= 0, lut[labels], raster)
    for i, j in np.argwhere(doubt & (labels < 0)):
        try:
            out[i, j] = count_assembly_modes(g, rho1, *point_of(i, j))
        except CertificationError:
            pass                        # on the curve itself: the count is not defined
    return out


#: a box farther from 0 than this many times its width is rastered in offsets from its origin
#: (:func:`rpr3alg.core.scale.joint_origin`): doubles cannot hold both its place and its pixels
FAR = 10**6


def far_box(box: tuple) -> bool:
    """Whether the raster box lies so far from 0, for its width, that its pixels are no longer
    apart in double precision (the slice ``rho1 = 1e20`` of the paper's manipulator)."""
    lo2, hi2, lo3, hi3 = (Fraction(x) for x in box)
    return max(abs(x) for x in (lo2, hi2, lo3, hi3)) > FAR * max(hi2 - lo2, hi3 - lo3)


def offset_unit(box: tuple) -> Fraction:
    """The unit of the offsets of a far box: the power of ten of its width."""
    lo2, hi2, lo3, hi3 = (Fraction(x) for x in box)
    return Fraction(10) ** floor_log10(max(hi2 - lo2, hi3 - lo3))


def joint_raster(DKpoly, g: Geometry, rho1: Fraction, box: tuple, resolution: int,
                 curve_points: np.ndarray, curve_angles: np.ndarray | None = None):
    """Raster of the joint slice: ``(rho2 grid, rho3 grid, modes, labels, regions)``;
    ``curve_points``: the traced curve as rows ``(rho2, rho3)``. The counting is done in units
    of the slice's length scale, so the result does not depend on the unit of length. For a
    box far from 0 (:func:`far_box`) the grids are the offsets from
    :func:`rpr3alg.core.scale.joint_origin`, counted on the sextic expanded about it, and the
    curve is placed by its ``curve_angles`` (rows ``(alpha, theta1)`` in degrees) with
    :func:`rpr3alg.maps.curves.joint_offsets`."""
    lo2, hi2, lo3, hi3 = (Fraction(x) for x in box)
    step2 = (hi2 - lo2) / (resolution - 1)
    step3 = (hi3 - lo3) / (resolution - 1)
    if far_box(box):
        origin, s = joint_origin(g, rho1), offset_unit(box)
        base2, base3 = lo2 - origin[0], lo3 - origin[1]
        x2 = np.array([float((base2 + k * step2) / s) for k in range(resolution)])
        x3 = np.array([float((base3 + k * step3) / s) for k in range(resolution)])
        X2, X3 = np.meshgrid(x2, x3)
        raster, doubt = count_modes_float(DKpoly, g, rho1, X2, X3, with_doubt=True, unit=s,
                                          origin=origin)
        ca = np.radians(np.asarray(curve_angles, dtype=float).reshape(-1, 2))
        c2, c3 = joint_offsets(g, rho1, ca[:, 0], ca[:, 1], origin, s)
        boundary = curve_mask(raster.shape, (c3 - float(base3 / s)) / float(step3 / s),
                              (c2 - float(base2 / s)) / float(step2 / s))
        r2, r3 = x2 * float(s), x3 * float(s)          # offsets in length units
    else:
        s = length_scale(g, rho1)
        r2 = np.array([float(lo2 + k * step2) for k in range(resolution)])
        r3 = np.array([float(lo3 + k * step3) for k in range(resolution)])
        u2 = np.array([float((lo2 + k * step2) / s) for k in range(resolution)])
        u3 = np.array([float((lo3 + k * step3) / s) for k in range(resolution)])
        U2, U3 = np.meshgrid(u2, u3)          # rows: rho3, columns: rho2
        raster, doubt = count_modes_float(DKpoly, g, rho1, U2, U3, with_doubt=True, unit=s)
        cp = np.asarray(curve_points, dtype=float).reshape(-1, 2) / float(s)
        boundary = curve_mask(raster.shape, (cp[:, 1] - float(lo3 / s)) / float(step3 / s),
                              (cp[:, 0] - float(lo2 / s)) / float(step2 / s))
    labels = label_regions(raster, boundary)

    def point_of(i, j):
        return lo2 + j * step2, lo3 + i * step3
    regions = certify_regions(g, rho1, raster, labels, point_of)
    return r2, r3, _labelled(raster, labels, regions, doubt, g, rho1, point_of), labels, regions


def cspace_raster(DKpoly, g: Geometry, rho1: Fraction, resolution: int,
                  curve_angles: np.ndarray, far: bool = False):
    """The same in ``(alpha, theta1)`` (degrees; ``curve_angles`` rows ``(alpha, theta1)``): a
    configuration has the count of its image by (9) (placed by its offsets from
    :func:`rpr3alg.core.scale.joint_origin` when the slice is ``far`` from 0)."""
    ang = np.linspace(-np.pi, np.pi, resolution)
    A, T = np.meshgrid(ang, ang)          # rows: theta1, columns: alpha
    if far:
        origin = joint_origin(g, rho1)
        s = offset_unit(default_box(g, rho1))
        U2, U3 = joint_offsets(g, rho1, A, T, origin, s)
        raster, doubt = count_modes_float(DKpoly, g, rho1, U2, U3, with_doubt=True, unit=s,
                                          origin=origin)
    else:
        origin = (Fraction(0), Fraction(0))
        s = length_scale(g, rho1)
        U2, U3 = joint_coordinates(g, rho1, A, T, unit=s)
        raster, doubt = count_modes_float(DKpoly, g, rho1, U2, U3, with_doubt=True, unit=s)
    step = 360.0 / (resolution - 1)
    ca = np.asarray(curve_angles, dtype=float).reshape(-1, 2)
    boundary = curve_mask(raster.shape, (ca[:, 1] + 180.0) / step, (ca[:, 0] + 180.0) / step)
    # the count changes across the preimages of the singular curves too: they show as edges
    # of the floating-point raster, kept out of the regions like the curve itself
    edges = np.zeros_like(boundary)
    edges[:-1, :] |= raster[:-1, :] != raster[1:, :]
    edges[1:, :] |= raster[:-1, :] != raster[1:, :]
    edges[:, :-1] |= raster[:, :-1] != raster[:, 1:]
    edges[:, 1:] |= raster[:, :-1] != raster[:, 1:]
    labels = label_regions(raster, boundary | edges)

    def point_of(i, j):       # 12 decimals in units of the scale: exact and scale-free
        return (origin[0] + Fraction(f"{U2[i, j]:.12f}") * s,
                origin[1] + Fraction(f"{U3[i, j]:.12f}") * s)
    regions = certify_regions(g, rho1, raster, labels, point_of)
    return (np.degrees(ang), _labelled(raster, labels, regions, doubt, g, rho1, point_of),
            labels, regions)


def box_text(box: tuple) -> list[str]:
    """The box as decimal text (``p/q`` for a bound without a finite decimal)."""
    out = []
    for x in box:
        x = Fraction(x)
        try:
            out.append(canonical_decimal(x))
        except ValueError:
            out.append(fraction_text(x))
    return out


def curve_in_box(points: np.ndarray, box: tuple) -> bool:
    """Whether a traced point ``(rho2, rho3)`` lies in the box."""
    lo2, hi2, lo3, hi3 = (float(x) for x in box)
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return bool(((p[:, 0] >= lo2) & (p[:, 0] <= hi2) & (p[:, 1] >= lo3)
                 & (p[:, 1] <= hi3)).any())


def run(DK: str, curves: str, geometry: Geometry, rho1: Fraction, raster: dict, modes: str,
        regions: str, config_regions: str, config_modes: str, sidecar: str) -> dict:
    """The stage: ``raster`` holds ``box`` (None means :func:`default_box`; the sidecar records
    the box used and ``box_source``), ``resolution`` and ``config_resolution``."""
    g, dk_path, curves_path = geometry, DK, curves
    out_modes, out_regions, out_config, out_config_modes = (modes, regions, config_regions,
                                                            config_modes)
    box, resolution, config_resolution = (raster["box"], raster["resolution"],
                                          raster["config_resolution"])
    rho1 = Fraction(rho1)
    if box is None:
        box, source = default_box(g, rho1), BOX_DEFAULT
    else:
        box, source = tuple(Fraction(x) for x in box), "config"
    DKpoly = read_poly(dk_path, DK_RING)
    curves = pd.read_csv(curves_path)
    nd = decimals_for(length_scale(g, rho1))
    joint_pts = curves[["rho2", "rho3"]].to_numpy(dtype=float)
    angles = curves[["alpha_deg", "theta1_deg"]].to_numpy(dtype=float)
    far = far_box(box)
    r2, r3, labels, _, regions = joint_raster(DKpoly, g, rho1, box, resolution, joint_pts,
                                              angles)
    R2, R3 = np.meshgrid(r2, r3)
    if far:     # the grid as offsets from the origin (the pixels apart), rho2, rho3 beside
        origin = joint_origin(g, rho1)
        nd_off = decimals_for(offset_unit(box))
        table = {"rho2": np.round(R2.ravel() + float(origin[0]), nd),
                 "rho3": np.round(R3.ravel() + float(origin[1]), nd),
                 "modes": labels.ravel(),
                 "rho2_offset": np.round(R2.ravel(), nd_off),
                 "rho3_offset": np.round(R3.ravel(), nd_off)}
    else:
        table = {"rho2": np.round(R2.ravel(), nd), "rho3": np.round(R3.ravel(), nd),
                 "modes": labels.ravel()}
    write_table(out_modes, pd.DataFrame(table))
    write_table(out_regions, pd.DataFrame([{
        "region": r.label + 1, "modes": r.modes, "pixels": r.pixels,
        "sample_rho2": str(r.sample[0]), "sample_rho3": str(r.sample[1]),
        "sample_rho2_display": float(r.sample[0]), "sample_rho3_display": float(r.sample[1]),
        "raster_count_agreed": r.float_count == r.modes} for r in regions]))
    ang, cmodes, cl, cregions = cspace_raster(DKpoly, g, rho1, config_resolution, angles, far)
    A, T = np.meshgrid(ang, ang)
    write_table(out_config_modes, pd.DataFrame({"alpha_deg": np.round(A.ravel(), 12),
                                                "theta1_deg": np.round(T.ravel(), 12),
                                                "modes": cmodes.ravel()}))
    rows = []
    for r in cregions:
        i, j = r.interior                          # where the figure writes the count
        rows.append({"region": r.label + 1, "modes": r.modes, "pixels": r.pixels,
                     "alpha_deg": float(ang[j]), "theta1_deg": float(ang[i]),
                     "raster_count_agreed": r.float_count == r.modes})
    write_table(out_config, pd.DataFrame(rows))
    summary = {"regions": len(regions), "mode_counts": sorted({r.modes for r in regions}),
               "config_regions": len(cregions),
               "curve_in_box": curve_in_box(joint_pts, box) if not far else
               curve_in_box(np.c_[joint_offsets(g, rho1, *np.radians(angles).T, origin)],
                            [x - origin[k // 2] for k, x in enumerate(box)])}
    if far:
        summary["offsets_from"] = box_text(joint_origin(g, rho1))
    write_sidecar(sidecar, "modes",
                  {"rho1": canonical_decimal(rho1), "box": box_text(box), "box_source": source,
                   "resolution": resolution, "config_resolution": config_resolution},
                  inputs=[dk_path, curves_path],
                  outputs=[out_modes, out_regions, out_config, out_config_modes], summary=summary)
    return summary

"""Stage ``modes``: the number of assembly modes (0, 2, 4 or 6) over the joint slice.

A raster of the box ``(rho2, rho3)`` is counted quickly (the real roots of the direct kinematics
sextic for every grid point at once, by companion-matrix eigenvalues in floating point), then split
into its connected regions of equal count. Each region gets its label from one *certified* count
(:func:`rpr3alg.direct_kinematics.count_assembly_modes`, exact leg lengths, ball arithmetic) at
its most interior grid point; the raster takes the certified labels. The same is done in the
configuration coordinates ``(alpha, theta1)``, where a point has the count of its image by (9):
the numbers written in the regions of the paper's Fig. 3.

A region thinner than the raster spacing (near some cusps) is not resolved by the raster.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np

from .curves import joint_coordinates
from .direct_kinematics import count_assembly_modes
from .errors import CertificationError
from .geometry import Geometry
from .polys import DK, fmpq


def _sextic_coefficient_arrays(DKpoly: flint.fmpq_mpoly, h2: Fraction, rho1: Fraction,
                               R2: np.ndarray, R3: np.ndarray) -> np.ndarray:
    """Coefficients (degree 0..6 in ``a``) of the sextic at every ``(R2, R3)`` (floats)."""
    P = DKpoly.subs({"R1": fmpq(rho1 * rho1)})
    h = float(h2) ** 0.5
    out = np.zeros((7,) + R2.shape)
    for exps, c in P.terms():
        ka, kh, _, e2, e3 = (int(e) for e in exps)
        out[ka] += float(c) * h ** kh * R2 ** e2 * R3 ** e3
    return out


def count_modes_float(DKpoly: flint.fmpq_mpoly, g: Geometry, rho1: Fraction,
                      rho2: np.ndarray, rho3: np.ndarray, with_doubt: bool = False):
    """Number of real roots of the sextic at every point (floating point: for rasters); with
    ``with_doubt``, also the mask of points where a root is too near the real axis to tell."""
    shape = np.shape(rho2)
    c = _sextic_coefficient_arrays(DKpoly, g.h2, rho1, np.ravel(rho2) ** 2,
                                   np.ravel(rho3) ** 2)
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
    counts = (counts - counts % 2).reshape(shape)
    if not with_doubt:
        return counts
    doubt = (((rel > 1e-10) & (rel < 1e-3)).any(axis=1) | (counts.ravel() % 2 == 1)
             | ((np.abs(lead) < 1e-6 * scale) & ~drop))
    return counts, doubt.reshape(shape)


def label_regions(values: np.ndarray, boundary: np.ndarray | None = None,
                  min_pixels: int = 3) -> np.ndarray:
    """Connected components (4-neighbours) of equal value outside the ``boundary`` pixels (those
    the singular curve passes through): an integer label per pixel, -1 on the boundary and in
    components smaller than ``min_pixels``."""
    ny, nx = values.shape
    labels = -np.ones((ny, nx), dtype=int)
    if boundary is not None:
        labels[boundary] = -2
    current = 0
    for i0 in range(ny):
        for j0 in range(nx):
            if labels[i0, j0] != -1:
                continue
            v = values[i0, j0]
            stack = [(i0, j0)]
            labels[i0, j0] = current
            while stack:
                i, j = stack.pop()
                for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                    a, b = i + di, j + dj
                    if 0 <= a < ny and 0 <= b < nx and labels[a, b] == -1 and values[a, b] == v:
                        labels[a, b] = current
                        stack.append((a, b))
            current += 1
    labels[labels == -2] = -1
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
    i = np.rint(rows).astype(int)
    j = np.rint(cols).astype(int)
    ok = (i >= 0) & (i < ny) & (j >= 0) & (j < nx)
    mask[i[ok], j[ok]] = True
    grown = mask.copy()
    grown[1:, :] |= mask[:-1, :]
    grown[:-1, :] |= mask[1:, :]
    grown[:, 1:] |= mask[:, :-1]
    grown[:, :-1] |= mask[:, 1:]
    return grown


def interior_points(mask: np.ndarray) -> list[tuple[int, int]]:
    """Pixels of ``mask`` from the most interior outwards (by repeated erosion)."""
    layers = []
    m = mask.copy()
    while m.any():
        layers.append(m)
        e = m.copy()
        e[1:, :] &= m[:-1, :]
        e[:-1, :] &= m[1:, :]
        e[:, 1:] &= m[:, :-1]
        e[:, :-1] &= m[:, 1:]
        m = e
    out = []
    for layer in reversed(layers):
        out += [tuple(p) for p in np.argwhere(layer)][:3]
    return out


@dataclass
class Region:
    label: int
    modes: int
    pixels: int
    sample: tuple[Fraction, Fraction]      # certified sample point (rho2, rho3)
    float_count: int


def certify_regions(g: Geometry, rho1: Fraction, raster: np.ndarray, labels: np.ndarray,
                    point_of) -> list[Region]:
    """Certified count of each region at an interior point; ``point_of(i, j)`` gives the exact
    joint point ``(rho2, rho3)`` of a pixel."""
    regions = []
    for lab in range(labels.max() + 1):
        mask = labels == lab
        fc = int(raster[mask][0])
        certified = None
        for i, j in interior_points(mask):
            r2, r3 = point_of(i, j)
            try:
                certified = (count_assembly_modes(g, rho1, r2, r3), (r2, r3))
                break
            except CertificationError:
                continue
        if certified is None:
            raise CertificationError(f"region {lab}: no interior point could be certified")
        regions.append(Region(lab, certified[0], int(mask.sum()), certified[1], fc))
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


def joint_raster(DKpoly, g: Geometry, rho1: Fraction, box: tuple, resolution: int,
                 curve_points: np.ndarray):
    """Raster of the joint slice: ``(rho2 grid, rho3 grid, modes, labels, regions)``;
    ``curve_points``: the traced curve as rows ``(rho2, rho3)``."""
    lo2, hi2, lo3, hi3 = (Fraction(x) for x in box)
    step2 = (hi2 - lo2) / (resolution - 1)
    step3 = (hi3 - lo3) / (resolution - 1)
    r2 = np.array([float(lo2 + k * step2) for k in range(resolution)])
    r3 = np.array([float(lo3 + k * step3) for k in range(resolution)])
    R2, R3 = np.meshgrid(r2, r3)          # rows: rho3, columns: rho2
    raster, doubt = count_modes_float(DKpoly, g, rho1, R2, R3, with_doubt=True)
    boundary = curve_mask(raster.shape, (curve_points[:, 1] - float(lo3)) / float(step3),
                          (curve_points[:, 0] - float(lo2)) / float(step2))
    labels = label_regions(raster, boundary)

    def point_of(i, j):
        return lo2 + j * step2, lo3 + i * step3
    regions = certify_regions(g, rho1, raster, labels, point_of)
    return r2, r3, _labelled(raster, labels, regions, doubt, g, rho1, point_of), labels, regions


def config_raster(DKpoly, g: Geometry, rho1: Fraction, resolution: int,
                  curve_angles: np.ndarray):
    """The same in ``(alpha, theta1)`` (degrees; ``curve_angles`` rows ``(alpha, theta1)``): a
    configuration has the count of its image by (9)."""
    ang = np.linspace(-np.pi, np.pi, resolution)
    A, T = np.meshgrid(ang, ang)          # rows: theta1, columns: alpha
    P2, P3 = joint_coordinates(g, float(rho1), A, T)
    raster, doubt = count_modes_float(DKpoly, g, rho1, P2, P3, with_doubt=True)
    step = 360.0 / (resolution - 1)
    boundary = curve_mask(raster.shape, (curve_angles[:, 1] + 180.0) / step,
                          (curve_angles[:, 0] + 180.0) / step)
    # the count changes across the preimages of the singular curves too: they show as edges
    # of the floating-point raster, kept out of the regions like the curve itself
    edges = np.zeros_like(boundary)
    edges[:-1, :] |= raster[:-1, :] != raster[1:, :]
    edges[1:, :] |= raster[:-1, :] != raster[1:, :]
    edges[:, :-1] |= raster[:, :-1] != raster[:, 1:]
    edges[:, 1:] |= raster[:, :-1] != raster[:, 1:]
    labels = label_regions(raster, boundary | edges)

    def point_of(i, j):
        return (Fraction(f"{P2[i, j]:.12f}"), Fraction(f"{P3[i, j]:.12f}"))
    regions = certify_regions(g, rho1, raster, labels, point_of)
    return (np.degrees(ang), _labelled(raster, labels, regions, doubt, g, rho1, point_of),
            labels, regions)


def run(dk_path: str, curves_path: str, g: Geometry, rho1: Fraction, box: tuple,
        resolution: int, config_resolution: int, out_modes: str, out_regions: str,
        out_config: str, out_config_modes: str) -> dict:
    from pathlib import Path

    import pandas as pd

    from .artifacts import read_poly, write_sidecar, write_table
    from .exact import canonical_decimal
    DKpoly = read_poly(dk_path, DK)
    curves = pd.read_csv(curves_path)
    r2, r3, labels, _, regions = joint_raster(DKpoly, g, rho1, box, resolution,
                                              curves[["rho2", "rho3"]].to_numpy())
    R2, R3 = np.meshgrid(r2, r3)
    write_table(out_modes, pd.DataFrame({"rho2": np.round(R2.ravel(), 12),
                                         "rho3": np.round(R3.ravel(), 12),
                                         "modes": labels.ravel()}))
    write_table(out_regions, pd.DataFrame([{
        "region": r.label + 1, "modes": r.modes, "pixels": r.pixels,
        "sample_rho2": str(r.sample[0]), "sample_rho3": str(r.sample[1]),
        "sample_rho2_display": float(r.sample[0]), "sample_rho3_display": float(r.sample[1]),
        "raster_count_agreed": r.float_count == r.modes} for r in regions]))
    ang, cmodes, cl, cregions = config_raster(DKpoly, g, rho1, config_resolution,
                                              curves[["alpha_deg", "theta1_deg"]].to_numpy())
    A, T = np.meshgrid(ang, ang)
    write_table(out_config_modes, pd.DataFrame({"alpha_deg": np.round(A.ravel(), 12),
                                                "theta1_deg": np.round(T.ravel(), 12),
                                                "modes": cmodes.ravel()}))
    rows = []
    for r in cregions:
        i, j = interior_points(cl == r.label)[0]   # where the figure writes the count
        rows.append({"region": r.label + 1, "modes": r.modes, "pixels": r.pixels,
                     "alpha_deg": float(ang[j]), "theta1_deg": float(ang[i]),
                     "raster_count_agreed": r.float_count == r.modes})
    write_table(out_config, pd.DataFrame(rows))
    summary = {"regions": len(regions), "mode_counts": sorted({r.modes for r in regions}),
               "config_regions": len(cregions)}
    write_sidecar(Path(out_modes).with_suffix(".json"), "modes",
                  {"rho1": canonical_decimal(rho1), "box": [str(x) for x in box],
                   "resolution": resolution, "config_resolution": config_resolution},
                  inputs=[dk_path, curves_path],
                  outputs=[out_modes, out_regions, out_config, out_config_modes], summary=summary)
    return summary

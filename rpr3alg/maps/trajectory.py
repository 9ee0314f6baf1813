"""Stage ``trajectory``: a non-singular change of assembly mode by a loop around a cusp.

The loop is a circle of the joint slice ``(rho2, rho3)`` around a cusp. It starts inside the
cusp's wedge (between its two arms, where three assembly modes meet near the cusp) on one of the
two *outer* modes of those three; the middle one meets a fold on either side and cannot go round.
The configuration ``(alpha, theta1)`` is then *tracked* along the loop: a predictor (the tangent
``d(alpha, theta1)/ds`` from the 2x2 Jacobian of ``(rho2, rho3)``) and a Newton corrector, with
steps small enough that Newton contracts, never a jump to the nearest root of a new solve. Along
the path the determinant of that Jacobian (zero exactly on the singular curve) stays away from 0;
its minimum is reported. Back at the start the configuration is another assembly mode: the mode
changed without meeting a singularity. A loop of the same radius that does not encircle a cusp
gives back the starting configuration (the contrast).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from types import SimpleNamespace

import flint
import numpy as np
import pandas as pd

from ..core.artifacts import read_poly, write_atomic, write_sidecar, write_table
from ..core.errors import DegenerateError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING
from ..plot import (CUSP_COLOUR, mpl, plot_cspace_curves, plot_joint_curves, save, show_modes,
                    stem_of)
from ..steps.direct_kinematics import assembly_modes
from .curves import cusp_clearance, joint_coordinates
from .modes import count_modes_float


class SliceMap:
    """``(alpha, theta1) -> (rho2, rho3)`` of a slice (equation (9)) and its Jacobian."""

    def __init__(self, g: Geometry, rho1: float):
        self.g, self.r = g, rho1
        self.d1, self.a2x = float(g.d1), float(g.A2x)
        self.p, self.h = float(g.p), math.sqrt(float(g.h2))
        self.a3x, self.a3y = float(g.A3x), float(g.A3y)

    def legs(self, al: float, th: float):
        """Leg vectors ``L2``, ``L3`` and their derivatives in ``alpha`` and ``theta1``."""
        c1, s1, ca, sa = math.cos(th), math.sin(th), math.cos(al), math.sin(al)
        r, d1, p, h = self.r, self.d1, self.p, self.h
        L2 = (r * c1 + d1 * ca - self.a2x, r * s1 + d1 * sa)
        L3 = (r * c1 + p * ca - h * sa - self.a3x, r * s1 + p * sa + h * ca - self.a3y)
        dL_th = (-r * s1, r * c1)
        dL2_al = (-d1 * sa, d1 * ca)
        dL3_al = (-p * sa - h * ca, p * ca - h * sa)
        return L2, L3, dL_th, dL2_al, dL3_al

    def value_jacobian(self, al: float, th: float):
        L2, L3, dth, d2a, d3a = self.legs(al, th)
        r2, r3 = math.hypot(*L2), math.hypot(*L3)
        # d rho = (L . dL) / rho
        J = np.array([[(L2[0] * d2a[0] + L2[1] * d2a[1]) / r2, (L2[0] * dth[0] + L2[1] * dth[1]) / r2],
                      [(L3[0] * d3a[0] + L3[1] * d3a[1]) / r3, (L3[0] * dth[0] + L3[1] * dth[1]) / r3]])
        return np.array([r2, r3]), J

    def pose(self, al: float, th: float):
        """Platform vertices ``B1, B2, B3``."""
        r, d1, p, h = self.r, self.d1, self.p, self.h
        B1 = np.array([r * math.cos(th), r * math.sin(th)])
        B2 = B1 + d1 * np.array([math.cos(al), math.sin(al)])
        B3 = B1 + np.array([p * math.cos(al) - h * math.sin(al), p * math.sin(al) + h * math.cos(al)])
        return B1, B2, B3


@dataclass
class Motion:
    """A configuration tracked along a loop of the joint slice."""

    s: np.ndarray          # loop parameter (radians of the circle)
    joint: np.ndarray      # (n, 2) rho2, rho3 of the loop
    cspace: np.ndarray     # (n, 2) alpha, theta1 tracked (radians, unwrapped)
    det: np.ndarray        # det d(rho2, rho3)/d(alpha, theta1) along the path
    complete: bool


def loop_point(center, radius, s):
    return np.array([center[0] + radius * math.cos(s), center[1] + radius * math.sin(s)])


def track(m: SliceMap, center, radius: float, s0: float, direction: float, conf0,
          max_step: float = 2e-3, det_floor: float = 1e-6) -> Motion:
    """Follow the configuration ``conf0`` (at loop parameter ``s0``) once round the loop."""
    s_list, j_list, c_list, d_list = [s0], [loop_point(center, radius, s0)], [np.array(conf0)], []
    _, J = m.value_jacobian(*conf0)
    d_list.append(np.linalg.det(J))
    s, x = s0, np.array(conf0, dtype=float)
    end = s0 + direction * 2 * math.pi
    ds = max_step
    while direction * (end - s) > 1e-15:
        step = min(ds, direction * (end - s))
        while True:
            s_new = s + direction * step
            target = loop_point(center, radius, s_new)
            dtarget = target - loop_point(center, radius, s)
            val, J = m.value_jacobian(*x)
            if abs(np.linalg.det(J)) < det_floor:
                return Motion(np.array(s_list), np.array(j_list), np.array(c_list),
                            np.array(d_list), False)
            y = x + np.linalg.solve(J, dtarget)            # predictor
            ok = False
            for _ in range(8):                              # Newton corrector
                v, Jy = m.value_jacobian(*y)
                dy = np.linalg.solve(Jy, target - v)
                y = y + dy
                # both components, not np.abs(dy).max(): the same test (a nan fails both),
                # without numpy's overhead on two numbers, 20000 times a loop
                if abs(dy[0]) < 1e-13 and abs(dy[1]) < 1e-13:
                    ok = True
                    break
            move = y - x
            if ok and abs(move[0]) < 0.05 and abs(move[1]) < 0.05:   # contraction: small moves
                break
            step /= 2
            if step < 1e-9:
                return Motion(np.array(s_list), np.array(j_list), np.array(c_list),
                            np.array(d_list), False)
        s, x = s_new, y
        _, J = m.value_jacobian(*x)
        s_list.append(s)
        j_list.append(target)
        c_list.append(x.copy())
        d_list.append(np.linalg.det(J))
        ds = min(max_step, step * 1.5)
    return Motion(np.array(s_list), np.array(j_list), np.array(c_list), np.array(d_list), True)


def _angle_diff(a, b):
    return (a - b + math.pi) % (2 * math.pi) - math.pi


def same_configuration(c1, c2, tol=1e-6) -> bool:
    return all(abs(_angle_diff(a, b)) < tol for a, b in zip(c1, c2))


def wedge_start(curves, cusp_xy, radius: float) -> float:
    """Loop parameter of the middle of the cusp's wedge: between the two points where the
    cusp's arms leave the circle."""
    xy = curves[["rho2", "rho3"]].to_numpy()
    d = np.hypot(*(xy - cusp_xy).T)
    k = int(np.argmin(d))
    br = curves["branch"].to_numpy()
    idx = np.where(br == br[k])[0]
    pos = int(np.where(idx == k)[0][0])
    arm = xy[idx]
    exits = []
    for step in (1, -1):
        i = pos
        for _ in range(len(arm)):
            i = (i + step) % len(arm)
            if math.dist(arm[i], cusp_xy) >= radius:
                exits.append(math.atan2(arm[i][1] - cusp_xy[1], arm[i][0] - cusp_xy[0]))
                break
    if len(exits) != 2:
        raise DegenerateError("the cusp's arms do not leave the loop: choose a smaller radius")
    a, b = exits
    return a + _angle_diff(b, a) / 2          # the short arc between the arms: the wedge


def _rational(x: float) -> Fraction:
    return Fraction(f"{x:.15f}")


@dataclass
class LoopResult:
    path: Motion
    start: tuple[float, float]
    end: tuple[float, float]
    changed: bool
    start_modes: list[tuple[float, float]]
    encircles: bool


def change_mode_around(g: Geometry, rho1: Fraction, curves, cusp_xy, cusp_conf,
                       radius: float, sextic: flint.fmpq_mpoly | None = None) -> LoopResult:
    """The loop around a cusp: start in the wedge on an outer mode, the direction that goes
    round without meeting a fold, and the tracked path (``sextic``: the direct kinematics of
    ``g`` if at hand, see :func:`rpr3alg.steps.direct_kinematics.assembly_modes`)."""
    m = SliceMap(g, float(rho1))
    s0 = wedge_start(curves, np.asarray(cusp_xy), radius)
    p0 = loop_point(cusp_xy, radius, s0)
    modes = [(float(q.alpha.mid()), float(q.theta1.mid()))
             for q in assembly_modes(g, rho1, _rational(p0[0]), _rational(p0[1]),
                                     sextic=sextic)]
    near = sorted(modes, key=lambda c: math.hypot(_angle_diff(c[0], cusp_conf[0]),
                                                  _angle_diff(c[1], cusp_conf[1])))[:3]
    if len(near) < 3:
        raise DegenerateError("fewer than three assembly modes in the cusp's wedge: the loop's "
                              "start is not inside the wedge (choose another radius)")
    # order the three along the line through the two farthest apart: the middle one is excluded
    pairs = [(i, j) for i in range(3) for j in range(i + 1, 3)]
    i, j = max(pairs, key=lambda ij: math.hypot(_angle_diff(near[ij[0]][0], near[ij[1]][0]),
                                                _angle_diff(near[ij[0]][1], near[ij[1]][1])))
    outer = [near[i], near[j]]
    for conf in outer:
        for direction in (1.0, -1.0):
            path = track(m, cusp_xy, radius, s0, direction, conf)
            if path.complete:
                end = tuple(path.cspace[-1])
                return LoopResult(path, conf, end, not same_configuration(conf, end), modes, True)
    cusp_point = SimpleNamespace(rho2=float(cusp_xy[0]), rho3=float(cusp_xy[1]))
    clear = cusp_clearance(cusp_point, curves, 3 * radius)
    raise DegenerateError(f"no outer mode goes round the loop of radius {radius} without meeting "
                          f"a singularity: other pieces of the singular curve pass {clear:.3g} "
                          f"from the cusp; choose a radius below {clear:.3g}")


def contrast_loop(g: Geometry, rho1: Fraction, curves, cusps_xy, radius: float,
                  around, sextic: flint.fmpq_mpoly | None = None) -> LoopResult:
    """A loop of the same radius centred on a point of the singular curve away from every cusp
    (it crosses that branch twice but encircles no cusp): every mode that goes round comes back
    to itself (``sextic`` as for :func:`change_mode_around`)."""
    m = SliceMap(g, float(rho1))
    xy = curves[["rho2", "rho3"]].to_numpy()
    cusps_xy = np.atleast_2d(cusps_xy)
    d_cusp = np.min(np.hypot(xy[:, None, 0] - cusps_xy[None, :, 0],
                             xy[:, None, 1] - cusps_xy[None, :, 1]), axis=1)
    d_around = np.hypot(*(xy - np.asarray(around)).T)
    cand = np.where((d_cusp > 3 * radius) & (d_around < 8 * radius))[0]
    if not len(cand):
        cand = np.where(d_cusp > 3 * radius)[0]
    center = xy[cand[np.argmin(d_around[cand])]]
    s0 = 0.0
    p0 = loop_point(center, radius, s0)
    modes = [(float(q.alpha.mid()), float(q.theta1.mid()))
             for q in assembly_modes(g, rho1, _rational(p0[0]), _rational(p0[1]),
                                     sextic=sextic)]
    for conf in modes:
        path = track(m, center, radius, s0, 1.0, conf)
        if path.complete:
            end = tuple(path.cspace[-1])
            return LoopResult(path, conf, end, not same_configuration(conf, end), modes, False)
    raise DegenerateError("no mode goes round the contrast loop")


TRAJECTORY_COLUMNS = ["s", "rho1", "rho2", "rho3", "alpha_deg", "theta1_deg", "B1x", "B1y",
                      "B2x", "B2y", "B3x", "B3y", "det"]


def path_table(g: Geometry, rho1: Fraction, path: Motion):
    m = SliceMap(g, float(rho1))
    rows = []
    for s, (r2, r3), (al, th), det in zip(path.s, path.joint, path.cspace, path.det):
        B1, B2, B3 = m.pose(al, th)
        rows.append({"s": s, "rho1": float(rho1), "rho2": r2, "rho3": r3,
                     "alpha_deg": math.degrees(al), "theta1_deg": math.degrees(th),
                     "B1x": B1[0], "B1y": B1[1], "B2x": B2[0], "B2y": B2[1], "B3x": B3[0],
                     "B3y": B3[1], "det": det})
    return pd.DataFrame(rows, columns=TRAJECTORY_COLUMNS).round(12)


def leg_length_error(g: Geometry, rho1: Fraction, path: Motion) -> float:
    """Largest difference between the loop's joint values and the leg lengths of the tracked
    configuration (equation (9))."""
    r2, r3 = joint_coordinates(g, float(rho1), path.cspace[:, 0], path.cspace[:, 1])
    return float(max(np.abs(r2 - path.joint[:, 0]).max(), np.abs(r3 - path.joint[:, 1]).max()))


def summary_of(g, rho1, res: LoopResult) -> dict:
    return {"encircles_cusp": res.encircles,
            "start_alpha_deg": math.degrees(res.start[0]),
            "start_theta1_deg": math.degrees(res.start[1]),
            "end_alpha_deg": math.degrees(_angle_diff(res.end[0], 0)),
            "end_theta1_deg": math.degrees(_angle_diff(res.end[1], 0)),
            "mode_changed": bool(res.changed),
            "end_is_an_assembly_mode_of_the_start": any(
                same_configuration(res.end, c, 1e-6) for c in res.start_modes),
            "min_abs_det": float(np.abs(res.path.det).min()),
            "max_leg_length_error": leg_length_error(g, rho1, res.path),
            "points": int(len(res.path.s))}


# --- figures and the stage ----------------------------------------------------------------------

def _draw_manipulator(ax, g: Geometry, row, colour, label):
    A = np.array([[0.0, 0.0], [float(g.A2x), 0.0], [float(g.A3x), float(g.A3y)]])
    B = np.array([[row.B1x, row.B1y], [row.B2x, row.B2y], [row.B3x, row.B3y]])
    ax.fill(A[:, 0], A[:, 1], facecolor="#dddddd", edgecolor="k", lw=1)
    for a, b in zip(A, B):
        ax.plot([a[0], b[0]], [a[1], b[1]], color=colour, lw=2)
    ax.fill(B[:, 0], B[:, 1], facecolor=colour, alpha=0.35, edgecolor=colour, lw=1.5,
            label=label)
    ax.plot(A[:, 0], A[:, 1], "ks", ms=5)


def figures(g: Geometry, rho1: Fraction, table, contrast, curves, DKpoly, cusps, cusp: str,
            stems: dict[str, Path], gif: str | Path) -> list:
    """Loop over the joint slice, path over the singular curves in (alpha, theta1), the
    manipulator at the start and the end, and a GIF of the motion; ``stems``: the stems of the
    figures ``joint``, ``config`` and ``manipulator`` (see :func:`rpr3alg.plot.stem_of`),
    ``gif`` the animation's path."""
    plt = mpl()
    paths = []
    # 1. the loop in the joint slice
    fig, ax = plt.subplots(figsize=(6.0, 5.6))
    c = cusps[cusps["cusp"] == cusp].iloc[0]
    w = 4 * (table["rho2"].max() - table["rho2"].min())
    r2 = np.linspace(c.rho2 - w, c.rho2 + w, 161)
    r3 = np.linspace(c.rho3 - w, c.rho3 + w, 161)
    R2, R3 = np.meshgrid(r2, r3)
    show_modes(ax, count_modes_float(DKpoly, g, rho1, R2, R3), (r2[0], r2[-1], r3[0], r3[-1]))
    plot_joint_curves(ax, curves, lw=1.0)
    ax.plot(table["rho2"], table["rho3"], color="#e67e22", lw=2, label="loop (mode change)")
    if contrast is not None:
        ax.plot(contrast["rho2"], contrast["rho3"], color="#27ae60", lw=2, ls="--",
                label="loop around no cusp")
    ax.scatter([c.rho2], [c.rho3], s=90, facecolors="none", edgecolors=CUSP_COLOUR, lw=1.5)
    ax.annotate(cusp, (c.rho2, c.rho3), xytext=(6, 6), textcoords="offset points",
                color=CUSP_COLOUR, fontweight="bold")
    ax.plot(table["rho2"].iloc[0], table["rho3"].iloc[0], "o", color="#e67e22", ms=6)
    ax.set_xlim(c.rho2 - w, c.rho2 + w)
    ax.set_ylim(c.rho3 - w, c.rho3 + w)
    ax.set_xlabel(r"$\rho_2$ (length units)")
    ax.set_ylabel(r"$\rho_3$ (length units)")
    ax.set_title(f"Loop around cusp {cusp}, $\\rho_1 = {float(rho1):g}$")
    ax.legend(loc="upper left", fontsize=8)
    paths += save(fig, stems["joint"])
    # 2. the tracked path in (alpha, theta1)
    fig, ax = plt.subplots(figsize=(6.0, 5.6))
    plot_cspace_curves(ax, curves)
    wa = (table["alpha_deg"] + 180) % 360 - 180
    wt = (table["theta1_deg"] + 180) % 360 - 180
    ax.plot(wa, wt, ".", color="#e67e22", ms=1.5, label="tracked configuration")
    ax.plot(wa.iloc[0], wt.iloc[0], "o", color="#2c3e50", label="start")
    ax.plot(wa.iloc[-1], wt.iloc[-1], "s", color="#8e44ad", label="end")
    ax.scatter([c.alpha_deg], [c.theta1_deg], s=80, facecolors="none", edgecolors=CUSP_COLOUR)
    ax.set_xlim(-180, 180)
    ax.set_ylim(-180, 180)
    ax.set_xlabel(r"$\alpha$ (degrees)")
    ax.set_ylabel(r"$\theta_1$ (degrees)")
    ax.set_title("Tracked path over the singular curves")
    ax.legend(fontsize=8, loc="lower left")
    paths += save(fig, stems["config"])
    # 3. the manipulator at the start and at the end
    fig, ax = plt.subplots(figsize=(6.0, 5.6))
    _draw_manipulator(ax, g, table.iloc[0], "#2c3e50", "start")
    _draw_manipulator(ax, g, table.iloc[-1], "#8e44ad", "end (same leg lengths)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (length units)")
    ax.set_ylabel("y (length units)")
    ax.set_title(f"Two assembly modes joined by the loop around cusp {cusp}")
    ax.legend(fontsize=8)
    paths += save(fig, stems["manipulator"])
    # 4. the animation
    paths.append(animation(g, table, Path(gif)))
    return paths


def animation(g: Geometry, table, path, frames: int = 48):
    """A GIF of the manipulator along a motion (12 frames a second): the still parts are drawn
    once, each frame restores them and draws only the legs, the platform and the title (Agg
    blitting) into a frame of Pillow's GIF writer."""
    import io

    from matplotlib.patches import Polygon
    from PIL import Image
    plt = mpl()
    fig, ax = plt.subplots(figsize=(4.8, 4.5), dpi=100)
    pts = np.concatenate([table[[f"B{i}x", f"B{i}y"]].to_numpy() for i in (1, 2, 3)] +
                         [[[0, 0], [float(g.A2x), 0], [float(g.A3x), float(g.A3y)]]])
    lo, hi = pts.min(axis=0) - 1, pts.max(axis=0) + 1
    idx = np.linspace(0, len(table) - 1, frames).astype(int)
    A = np.array([[0.0, 0.0], [float(g.A2x), 0.0], [float(g.A3x), float(g.A3y)]])
    colour = "#e67e22"
    ax.fill(A[:, 0], A[:, 1], facecolor="#dddddd", edgecolor="k", lw=1)
    legs = [ax.plot([], [], color=colour, lw=2, animated=True)[0] for _ in range(3)]
    platform = Polygon(np.zeros((3, 2)), closed=True, facecolor=colour, alpha=0.35,
                       edgecolor=colour, lw=1.5, animated=True)
    ax.add_patch(platform)
    joints = ax.plot(A[:, 0], A[:, 1], "ks", ms=5, animated=True)[0]
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    title = ax.set_title("", fontsize=9)
    title.set_animated(True)
    fig.canvas.draw()                                    # the still parts, once
    still = fig.canvas.copy_from_bbox(fig.bbox)
    images = []
    for k in idx:
        row = table.iloc[k]
        B = np.array([[row.B1x, row.B1y], [row.B2x, row.B2y], [row.B3x, row.B3y]])
        for line, a, b in zip(legs, A, B):
            line.set_data([a[0], b[0]], [a[1], b[1]])
        platform.set_xy(B)
        title.set_text(f"rho2 = {row.rho2:.3f}, rho3 = {row.rho3:.3f}")
        fig.canvas.restore_region(still)
        for artist in (*legs, platform, joints, title):
            ax.draw_artist(artist)
        # a few colours suffice for a line drawing: the fast octree palette, 64 of them
        images.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).convert("RGB")
                      .quantize(colors=64, method=Image.Quantize.FASTOCTREE))
    plt.close(fig)
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=83,
                   loop=0)
    write_atomic(path, buf.getvalue())
    return path


def run(curves: str, cusps: str, DK: str, geometry: Geometry, rho1: Fraction, cusp: str,
        radius: Fraction, contrast: bool, table: str, contrast_table: str, summary: str, gif: str,
        joint_png: str, joint_svg: str, joint_pdf: str, config_png: str, config_svg: str,
        config_pdf: str, manipulator_png: str, manipulator_svg: str, manipulator_pdf: str,
        sidecar: str) -> dict:
    """The stage: the loop around ``cusp`` (``table``), its summary, the contrast loop around no
    cusp (``contrast_table``, empty when ``contrast`` is false), the figures and the GIF."""
    g, curves_path, cusps_path, dk_path, out, spath = geometry, curves, cusps, DK, table, summary
    radius = float(radius)             # display geometry: the loop is traced in floats
    stems = {"joint": stem_of(joint_png, joint_svg, joint_pdf),
             "config": stem_of(config_png, config_svg, config_pdf),
             "manipulator": stem_of(manipulator_png, manipulator_svg, manipulator_pdf)}
    curves = pd.read_csv(curves_path)
    cusps = pd.read_csv(cusps_path)
    DKpoly = read_poly(dk_path, DK_RING)
    row = cusps[cusps["cusp"] == cusp]
    if row.empty:
        raise DegenerateError(f"the slice rho1 = {canonical_decimal(rho1)} has no cusp {cusp} "
                              f"(its cusps: {', '.join(cusps['cusp'])})")
    c = row.iloc[0]
    res = change_mode_around(g, rho1, curves, (c.rho2, c.rho3),
                             (math.radians(c.alpha_deg), math.radians(c.theta1_deg)), radius,
                             DKpoly)
    frame = path_table(g, rho1, res.path)
    write_table(out, frame)
    result = summary_of(g, rho1, res)
    outs = [out]
    ctable = None
    if contrast:
        cres = contrast_loop(g, rho1, curves, cusps[["rho2", "rho3"]].to_numpy(), radius,
                             (c.rho2, c.rho3), DKpoly)
        ctable = path_table(g, rho1, cres.path)
        write_table(contrast_table, ctable)
        outs.append(contrast_table)
        result["contrast"] = summary_of(g, rho1, cres)
    else:                              # declared by the rule: written, empty
        write_table(contrast_table, frame.iloc[:0])
        outs.append(contrast_table)    # and listed, as every file a stage writes
    outs += figures(g, rho1, frame, ctable, curves, DKpoly, cusps, cusp, stems, gif)
    write_atomic(spath, json.dumps(result, indent=2, sort_keys=True) + "\n")
    write_sidecar(sidecar, "trajectory",
                  {"rho1": canonical_decimal(rho1), "cusp": cusp, "radius": radius,
                   "contrast": contrast}, inputs=[curves_path, cusps_path, dk_path],
                  outputs=outs + [spath], summary=result)
    return result

"""Stage ``cusps``: step 7 of the paper, the triple-solution check.

A couple ``(alpha, theta1)`` of ``backsub`` is a cusp point when three assembly modes coincide
there. Its joint values ``(rho1, rho2, rho3)`` are known as balls (equation (9)), so the direct
kinematics sextic is known as a ball polynomial; Pellet's test then proves that exactly three of
its roots (counted with multiplicity) lie in a tiny disk around the couple's ``tan(alpha/2)``,
and the other three outside it.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import flint
import pandas as pd

from ..core.artifacts import read_poly, write_sidecar, write_table
from ..core.balls import (arb_q, ball_from_text, ball_text, chart_angle, display, h_ball,
                          half_angle_to_degrees, radius, reversed_poly, rotated_poly, to_degrees,
                          working_digits)
from ..core.errors import CertificationError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING
from .direct_kinematics import leg_lengths, pellet_count, sextic_at
from .roots import read_roots


@dataclass
class CuspCheck:
    """The verdict of the triple-solution check on one couple."""

    a: flint.arb
    t: flint.arb | None
    alpha_deg: flint.arb
    theta1_deg: flint.arb
    rho2: flint.arb
    rho3: flint.arb
    multiplicity: int            # roots of the sextic in the disk (3 for a cusp)
    disk_radius: flint.arb

    @property
    def is_cusp(self) -> bool:
        return self.multiplicity == 3


def disk_radii(digits: int, a: flint.arb) -> list[flint.arb]:
    """Radii of the inclusion disks to try, relative to ``max(1, |a|)``: far above the cluster
    radius ``~10^(-digits/3)`` of a triple root known to ``10^-digits``, far below the distance
    to the other roots. The first, ``10^(-digits/6)``, decides in the cases met so far."""
    scale = max(flint.arb(1), abs(a).upper())
    return [flint.arb(10) ** (-max(digits // k, 2)) * scale for k in (6, 5, 8, 12)]


def triple_solution_check(g: Geometry, rho1, a: flint.arb, t: flint.arb | None,
                          digits: int, sextic: flint.fmpq_mpoly | None = None,
                          chart: str = "a") -> CuspCheck:
    """Run Pellet's test on the sextic at the joint values of the couple ``(a, t)``.

    ``chart = "1/a"`` when ``a`` holds ``cot(alpha/2)`` (alpha near 180 degrees): the test then
    runs on the reversed sextic; ``"a+90"`` when ``a`` holds ``tan((alpha - 90 deg)/2)``: on the
    rotated sextic; ``t = None`` is ``theta1 = 180`` degrees. Raises
    :class:`CertificationError` when no disk radius decides the number of roots (the balls are
    too wide: raise ``precision_digits``)."""
    h = h_ball(g.h2)
    alpha = chart_angle(a, chart)
    theta1 = flint.arb.pi() if t is None else 2 * t.atan()
    rho2, rho3 = leg_lengths(g, rho1, alpha, theta1)
    r1 = arb_q(rho1)
    f = sextic_at(g, h, r1 * r1, rho2 * rho2, rho3 * rho3, sextic)
    if chart == "1/a":
        f = reversed_poly(f, 6)
    elif chart == "a+90":
        f = rotated_poly(f, 6)
    # Pellet's count is a proof for each disk: 3 roots in a disk far smaller than the distance
    # to the others (and far larger than the ball of a) is the triple solution; fewer than 3
    # in a disk larger than the cluster radius 10^(-digits/3) proves there is none. More than 3
    # proves nothing (a fourth solution close by, as near congruent designs have): a smaller
    # disk may still separate it, else the precision is not enough.
    more: list[tuple[int, flint.arb]] = []       # disks holding more than 3: no verdict
    for disk in disk_radii(digits, a):
        k = pellet_count(f, flint.acb(a), disk)
        if k is not None and k <= 3:
            return CuspCheck(a=a, t=t, alpha_deg=to_degrees(alpha), theta1_deg=to_degrees(theta1),
                             rho2=rho2, rho3=rho3, multiplicity=k, disk_radius=disk)
        if k is not None:
            more.append((k, disk))
    where = (f"alpha = {float(to_degrees(alpha).mid()):.6f} deg, "
             f"theta1 = {float(to_degrees(theta1).mid()):.6f} deg")
    if more:
        k, disk = min(more, key=lambda kr: kr[1])
        raise CertificationError(
            f"triple-solution check undecided at {where} with {digits} digits: {k} solutions of "
            f"the direct kinematics lie within {float(disk.mid()):.1e} of the couple (a "
            "fourth one too close to tell from the three of a cusp, as in designs near a "
            "congruent or similar base and platform); raise precision_digits")
    raise CertificationError(
        f"triple-solution check undecided at {where} with {digits} digits; raise "
        "precision_digits")


CUSP_COLUMNS = ["cusp", "alpha_deg", "theta1_deg", "rho2", "rho3", "radius", "multiplicity",
                "disk_radius", "alpha_ball", "theta1_ball", "rho2_ball", "rho3_ball"]
REJECTED_COLUMNS = ["root", "candidate", "alpha_deg", "theta1_deg", "stage", "reason"]


def cusp_label(i: int) -> str:
    """A, B, ..., Z, AA, AB, ..."""
    s = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        s = chr(65 + r) + s
    return s


def run(couples: str, roots: str, DK: str, geometry: Geometry, rho1: Fraction, digits: int,
        method: str, cusps: str, rejected: str, sidecar: str) -> dict:
    """The stage: check every couple; write ``cusps.csv`` (ordered by theta1) and
    ``rejected.csv``."""
    g = geometry
    couples_path, roots_path, dk_path, out_cusps, out_rejected = couples, roots, DK, cusps, rejected
    couples = pd.read_csv(couples_path, dtype=str, keep_default_na=False)
    sextic = read_poly(dk_path, DK_RING)
    cusps, rejected = [], []
    with working_digits(digits):
        roots = read_roots(roots_path)
        for row in couples.itertuples(index=False):
            t = roots[int(row.root) - 1]
            theta = display(half_angle_to_degrees(t)) if t is not None else "180"
            if row.verdict != "couple":
                rejected.append({"root": row.root, "candidate": row.candidate,
                                 "alpha_deg": row.alpha_deg, "theta1_deg": theta,
                                 "stage": "backsub", "reason": row.verdict})
                continue
            chk = triple_solution_check(g, rho1, ball_from_text(row.a), t, digits, sextic,
                                        row.chart)
            if chk.is_cusp:
                cusps.append(chk)
            else:
                found = f"{chk.multiplicity} direct-kinematic solution(s) in the disk, not 3"
                rejected.append({"root": row.root, "candidate": row.candidate,
                                 "alpha_deg": display(chk.alpha_deg), "theta1_deg": theta,
                                 "stage": "cusps", "reason": found})
        cusps.sort(key=lambda c: float(c.theta1_deg.mid()))
        rows = []
        for i, c in enumerate(cusps):
            vals = (c.alpha_deg, c.theta1_deg, c.rho2, c.rho3)
            rows.append({"cusp": cusp_label(i), "alpha_deg": display(c.alpha_deg),
                         "theta1_deg": display(c.theta1_deg), "rho2": display(c.rho2),
                         "rho3": display(c.rho3),
                         "radius": f"{max(radius(v) for v in vals):.3e}",
                         "multiplicity": c.multiplicity,
                         "disk_radius": f"{float(c.disk_radius.mid()):.1e}",
                         "alpha_ball": ball_text(c.alpha_deg, 30),
                         "theta1_ball": ball_text(c.theta1_deg, 30),
                         "rho2_ball": ball_text(c.rho2, 30), "rho3_ball": ball_text(c.rho3, 30)})
    write_table(out_cusps, pd.DataFrame(rows, columns=CUSP_COLUMNS))
    write_table(out_rejected, pd.DataFrame(rejected, columns=REJECTED_COLUMNS))
    summary = {"cusps": len(rows), "rejected": len(rejected)}
    write_sidecar(sidecar, "cusps",
                  {"geometry": g.as_text(), "rho1": canonical_decimal(rho1),
                   "precision_digits": digits, "method": method},
                  inputs=[couples_path, roots_path, dk_path], outputs=[out_cusps, out_rejected],
                  summary=summary)
    return summary

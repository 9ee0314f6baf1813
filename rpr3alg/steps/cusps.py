"""Stage ``cusps``: step 7 of the paper, the triple-solution check, and the proof that no cusp
lies elsewhere.

A couple ``(alpha, theta1)`` of ``backsub`` is a cusp point when three assembly modes coincide
there. Its joint values ``(rho1, rho2, rho3)`` are known as balls (equation (9)), so the direct
kinematics sextic is known as a ball polynomial; Pellet's test then proves that exactly three of
its roots (counted with multiplicity) lie in a tiny disk around the couple's ``tan(alpha/2)``,
and the other three outside it (:func:`rpr3alg.steps.direct_kinematics.triple_solution_check`).
The completeness proof (:mod:`rpr3alg.steps.completeness`) then decides every other place of the
slice where three solutions could meet: ``cusps.json`` says ``"complete": "proved"`` or lists
what it could not decide, and a cusp found outside ``Q`` is in ``cusps.csv`` with its place.
"""
from __future__ import annotations

from fractions import Fraction

import flint

from ..core.artifacts import read_poly, read_table, write_sidecar, write_table
from ..core.balls import (arb_q, ball_from_text, ball_text, display, escalated, h_ball,
                          half_angle_to_degrees, radius, to_degrees, working_digits)
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING
from ..core.polys import SLICE
from ..core.verdicts import SliceCompleteness
from .backsub import ExactSlice, backsubstitute, roots_at, test_pair
from .completeness import complete_cusps, prove_slice
from .direct_kinematics import triple_solution_check
from .roots import read_roots


CUSP_COLUMNS = ["cusp", "alpha_deg", "theta1_deg", "rho2", "rho3", "radius", "multiplicity",
                "disk_radius", "alpha_ball", "theta1_ball", "rho2_ball", "rho3_ball", "factor"]
REJECTED_COLUMNS = ["root", "candidate", "alpha_deg", "theta1_deg", "stage", "reason"]
COMPLETENESS_COLUMNS = ["candidate", "where", "decided", "cusps", "verdict"]


def cusp_label(i: int) -> str:
    """A, B, ..., Z, AA, AB, ..."""
    s = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        s = chr(65 + r) + s
    return s


def _couples_of(table: list[dict]) -> list[dict]:
    """The rows of ``couples.csv`` with their ball ``a`` read at the working precision."""
    return [{**row, "a": ball_from_text(row["a"]) if row["verdict"] == "couple" else None}
            for row in table]


def _couples_again(polys: dict, Q: flint.fmpq_mpoly, g: Geometry, rho1: Fraction, method: str,
                   digits: int, listed: list, name: str) -> tuple[list[dict], list]:
    """The couples and the roots of ``Q`` computed again at ``digits`` (beyond the precision
    of the artifacts ``couples.csv`` and ``roots.csv``): the backsub stage's work, by its
    functions, on the exact polynomials."""
    ts = roots_at(Q, g.h2, digits, listed, name)
    f_name, g_name, _ = test_pair(method, g.h2 == 0)
    bs = backsubstitute(polys[f_name], polys[g_name], ts, h_ball(g.h2), arb_q(rho1), digits,
                        ExactSlice(Q, g.h2, rho1))
    rows, per_root = [], {}
    for c in bs.candidates:
        per_root[c.root] = per_root.get(c.root, 0) + 1
        rows.append({"root": str(c.root + 1), "candidate": str(per_root[c.root]),
                     "alpha_deg": display(to_degrees(c.alpha)) if c.real else "",
                     "verdict": c.verdict, "chart": c.chart,
                     "a": c.a.real if c.verdict == "couple" else None})
    return rows, ts


def check_couples(g: Geometry, rho1: Fraction, couples: list[dict], roots: list, sextic,
                  Jp, Kp, K2p, Qp, digits: int) -> tuple[list, list[dict], list[dict]]:
    """Step 7 on every couple and the completeness proof, at ``digits``: the cusps (``(factor,
    check)`` pairs), the rejected candidates and the rows of ``completeness.csv``."""
    found, rejected = [], []
    for row in couples:
        t = roots[int(row["root"]) - 1]
        theta = display(half_angle_to_degrees(t)) if t is not None else "180"
        if row["verdict"] != "couple":
            rejected.append({"root": row["root"], "candidate": row["candidate"],
                             "alpha_deg": row["alpha_deg"], "theta1_deg": theta,
                             "stage": "backsub", "reason": row["verdict"]})
            continue
        chk = triple_solution_check(g, rho1, row["a"], t, digits, sextic, row["chart"])
        if chk.is_cusp:
            found.append((int(row["root"]), chk))
        else:
            found_k = f"{chk.multiplicity} direct-kinematic solution(s) in the disk, not 3"
            rejected.append({"root": row["root"], "candidate": row["candidate"],
                             "alpha_deg": display(chk.alpha_deg), "theta1_deg": theta,
                             "stage": "cusps", "reason": found_k})
    comp = prove_slice(g, rho1, Jp, Kp, K2p, sextic, Qp, roots, digits)
    joined, comp_rows = complete_cusps(g, rho1, found, roots, digits, sextic, comp)
    joined.sort(key=lambda fc: float(fc[1].theta1_deg.mid()))
    return joined, rejected, comp_rows


def run(couples: str, roots: str, DK: str, F1: str, E1: str, J: str, K: str, K2: str, Q: str,
        geometry: Geometry, rho1: Fraction, digits: int, method: str, cusps: str,
        rejected: str, completeness: str, sidecar: str) -> dict:
    """The stage: check every couple; prove that no cusp lies elsewhere (or find it); write
    ``cusps.csv`` (ordered by theta1), ``rejected.csv`` and ``completeness.csv``. At ``digits``
    or, where a check stays undecided, at the next precision of
    :func:`rpr3alg.core.balls.precision_ladder`, the roots and couples then computed again at
    that precision from ``Q`` and the route's pair (the sidecar records the precision used)."""
    g = geometry
    couples_path, roots_path, dk_path, out_cusps, out_rejected = couples, roots, DK, cusps, rejected
    pair_paths = {"F1": F1, "E1": E1, "J": J, "K": K}
    kernel_paths = [J, K, K2, Q]
    table = read_table(couples_path)
    sextic = read_poly(dk_path, DK_RING)
    Jp, Kp, K2p, Qp = (read_poly(p, SLICE) for p in kernel_paths)
    f_name, g_name, _ = test_pair(method, g.h2 == 0)
    polys: dict = {}            # the route's pair, read when first needed (E1 is large)

    def attempt(d: int):
        with working_digits(d):
            listed = read_roots(roots_path)
            if d == digits:
                rows, ts = _couples_of(table), listed
            else:
                polys.update((n, read_poly(pair_paths[n], SLICE)) for n in (f_name, g_name)
                             if n not in polys)
                rows, ts = _couples_again(polys, Qp, g, rho1, method, d, listed, roots_path)
            return check_couples(g, rho1, rows, ts, sextic, Jp, Kp, K2p, Qp, d)

    def open_rows(result) -> str | None:       # a completeness proof left open: more digits
        left = [f"{r['where']}: {r['verdict']}" for r in result[2] if r["decided"] != "yes"]
        return f"completeness not proved ({left[0]})" if left else None

    (joined, rejected, comp_rows), used, tried = escalated(
        attempt, digits, f"cusps of {g.name} at rho1 = {canonical_decimal(Fraction(rho1))}",
        unsettled=open_rows)
    with working_digits(used):
        rows = []
        for i, (factor, c) in enumerate(joined):
            vals = (c.alpha_deg, c.theta1_deg, c.rho2, c.rho3)
            rows.append({"cusp": cusp_label(i), "alpha_deg": display(c.alpha_deg),
                         "theta1_deg": display(c.theta1_deg), "rho2": display(c.rho2),
                         "rho3": display(c.rho3),
                         "radius": f"{max(radius(v) for v in vals):.3e}",
                         "multiplicity": c.multiplicity,
                         "disk_radius": f"{float(c.disk_radius.mid()):.1e}",
                         "alpha_ball": ball_text(c.alpha_deg, 30),
                         "theta1_ball": ball_text(c.theta1_deg, 30),
                         "rho2_ball": ball_text(c.rho2, 30), "rho3_ball": ball_text(c.rho3, 30),
                         "factor": factor})
    write_table(out_cusps, rows, CUSP_COLUMNS)
    write_table(out_rejected, rejected, REJECTED_COLUMNS)
    write_table(completeness, comp_rows, COMPLETENESS_COLUMNS)
    undecided = [f"{r['where']}: {r['verdict']}" for r in comp_rows if r["decided"] != "yes"]
    summary = {"cusps": len(rows), "rejected": len(rejected),
               "outside_Q": sum(1 for r in rows if not r["factor"].startswith("Q")),
               "complete": SliceCompleteness.of(not undecided), "undecided": undecided,
               "digits_used": used, "digits_tried": list(tried),
               "couples": "couples.csv" if used == digits else
               f"computed again at {used} digits from Q and the route's pair"}
    write_sidecar(sidecar, "cusps",
                  {"geometry": g.as_text(), "rho1": canonical_decimal(rho1),
                   "precision_digits": digits, "method": method},
                  inputs=[couples_path, roots_path, dk_path,
                          *(pair_paths[n] for n in (f_name, g_name) if n not in ("J", "K")),
                          *kernel_paths],
                  outputs=[out_cusps, out_rejected, completeness], summary=summary)
    return summary

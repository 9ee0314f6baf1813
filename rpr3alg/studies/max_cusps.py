"""Stage ``max-cusps``: the largest number of cusps over all slices of each geometry.

The paper states that "no manipulators were found with more than eight cusp points". For each
geometry of the study (named geometries of the config, then seeded random ones), the exact
critical values of :mod:`rpr3alg.sweeps.critical` cut ``[from, to]`` into intervals of constant cusp
count, and each interval is visited once, by one certified slice: the maximum over the
geometry's slices in the range is the maximum of those counts, with no slice stepped over. Each
geometry reaching the study's maximum is re-analysed on its best slice by the full exact
pipeline (paper route, certified cusps) and drawn.
"""
from __future__ import annotations

import math
import random
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pandas as pd

from ..core.checks import SWEEP_DIGITS
from ..core.artifacts import write_atomic, write_sidecar, write_table
from ..core.balls import ball_text, display, escalated
from ..core.errors import CertificationError, Rpr3algError
from ..core.exact import canonical_decimal, parse_decimal
from ..core.geometry import Geometry
from ..core.scale import round_outward
from ..core.verdicts import RangeCompleteness
from ..maps.curves import curves_table, trace_singular_curve
from ..plot import FIGURE_EXTS, CUSP_COLOUR, circle_cusps, mpl, plot_joint_curves, save
from ..steps.derive import derived
from ..steps.pipeline import analyse_slice
from ..sweeps.critical import critical_values
from ..sweeps.completeness import range_completeness
from ..sweeps.sweep import symbolic_factors
from .sampling import GEOMETRY_RANGES, batch_pairs, random_geometry

COLUMNS = ["geometry", "A2x", "A3x", "A3y", "d1", "d2", "d3", "rho1_from", "rho1_to",
           "intervals", "critical_values", "primes", "max_cusps", "best_rho1_lo",
           "best_rho1_hi", "best_rho1", "counts_seen", "complete"]


def study_geometries(seed: int, n: int, named: list[Geometry]) -> list[Geometry]:
    """The named geometries, then ``n`` random ones drawn from ``seed`` (the ranges of
    :mod:`rpr3alg.studies.sampling`)."""
    rng = random.Random(seed)
    return list(named) + [random_geometry(rng, f"m{seed}_{i}") for i in range(n)]


def geometry_maximum(g: Geometry, start: Fraction, stop: Fraction,
                     digits: int = SWEEP_DIGITS) -> dict:
    """The maximum cusp count over the slices ``rho1`` in ``[start, stop]`` of ``g``, from one
    certified slice per interval between consecutive candidate critical values. ``degenerate``:
    what a degenerate design reduced (:func:`rpr3alg.steps.derive.degenerate_design`), or ""."""
    Q, cofactors = symbolic_factors(g)
    crit, gaps, _, primes = critical_values(g, start, stop, digits, Q)
    complete, _table = range_completeness(g, start, stop, Q, list(cofactors), digits)
    visited = [gp for gp in gaps if gp is not None]
    undecided = [gp for gp in visited if gp[1] is None]    # no route decided their sample
    visited = [gp for gp in visited if gp[1] is not None]
    if not visited:
        raise CertificationError(f"geometry {g.name}: no interval of rho1 in [{start}, {stop}] "
                                 "has a decided cusp count")
    best = max(visited, key=lambda gp: gp[1])   # the first interval reaching the maximum
    # the widest interval of the maximal count is the easiest slice to look at
    widest = max((gp for gp in visited if gp[1] == best[1]), key=lambda gp: gp[3] - gp[2])
    return {"geometry": g.name, **{k: canonical_decimal(v) for k, v in g.values().items()},
            "rho1_from": canonical_decimal(start), "rho1_to": canonical_decimal(stop),
            "intervals": len(visited), "critical_values": len(crit), "primes": primes,
            "max_cusps": best[1], "best_rho1_lo": _dec(widest[2], "floor"),
            "best_rho1_hi": _dec(widest[3], "ceil"),
            "best_rho1": canonical_decimal(shortest_decimal_between(widest[2], widest[3])),
            "counts_seen": " ".join(str(c) for c in sorted({gp[1] for gp in visited}))
            + (f" (and {len(undecided)} interval(s) undecided)" if undecided else ""),
            "complete": complete,
            # a degenerate design is analysed on its reduced polynomials: said, never silently
            "degenerate": derived(g).degenerate}


def shortest_decimal_between(a: Fraction, b: Fraction) -> Fraction:
    """The decimal with fewest digits strictly inside ``(a, b)`` (a slice easy to type).

    >>> shortest_decimal_between(Fraction("28.0949"), Fraction("28.1074"))
    Fraction(281, 10)
    """
    k = 0
    while True:
        d = Fraction(math.floor(a * 10**k) + 1, 10**k)
        if d < b:
            return d
        k += 1


def _dec(x: Fraction, rounding: str) -> str:
    """``x`` rounded outward to 15 decimals (a display of an exact interval end)."""
    return canonical_decimal(round_outward(x, Fraction(1, 10**15), up=rounding == "ceil"))


def run_max_cusps_batch(seed: int, geometries: int, include: list[Geometry],
                        rho1_range: tuple[Fraction, ...], batch: int, batches: int, digits: int,
                        table: str, sidecar: str) -> dict:
    """The stage ``max_cusps_batch``: the geometries of batch ``batch``, each over every count
    interval of ``rho1_range`` (``from:to``)."""
    n, named, out = geometries, include, table
    start, stop = rho1_range
    geos = batch_pairs(study_geometries(seed, n, named), batch, batches)
    rows = []
    for k, g in enumerate(geos, 1):
        try:
            rows.append(geometry_maximum(g, start, stop, digits))
        except Rpr3algError as exc:     # one design: recorded, the study goes on
            rows.append({"geometry": g.name,
                         **{c: canonical_decimal(v) for c, v in g.values().items()},
                         "rho1_from": canonical_decimal(start), "rho1_to": canonical_decimal(stop),
                         "intervals": 0, "max_cusps": "",
                         "complete": f"{FAILED}: {failure_text(exc)}"})
        print(f"max-cusps batch {batch}: geometry {k}/{len(geos)} {g.name}: "
              f"{rows[-1]['max_cusps']} cusps at most ({rows[-1]['intervals']} intervals)",
              file=sys.stderr, flush=True)
    write_table(out, pd.DataFrame(rows, columns=COLUMNS))
    write_sidecar(sidecar, "max_cusps",
                  {"seed": seed, "geometries": n, "named": [g.name for g in named],
                   "from": str(start), "to": str(stop), "batch": batch, "batches": batches,
                   "digits": digits}, outputs=[out], summary={"geometries": len(rows)})
    return {"geometries": len(rows)}


def prove_maximum(g: Geometry, rho1: Fraction, digits: int = 60):
    """The certified cusps of the slice ``rho1`` of ``g`` by the full exact pipeline, at
    ``digits`` or at more where that does not decide
    (:func:`rpr3alg.core.balls.precision_ladder`)."""
    cusps, _, _ = escalated(lambda d: analyse_slice(g, rho1, route="paper", digits=d).cusps,
                            digits, f"max-cusps: {g.name} at rho1 = {canonical_decimal(rho1)}")
    return cusps


FAILED = "failed"       # the start of the column complete of a design the batch could not study


def failure_text(exc: BaseException) -> str:
    """One line for a design whose proof or figure failed (its error's message)."""
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def run(batches: list[str], include: list[Geometry], digits: int, table: str, cusps: str,
        verdict: str, sidecar: str, figures: str, max_figures: int = 4) -> str:
    """The stage ``max_cusps``: the study's table, the proving cusps of the geometries reaching
    the maximum, their slices drawn (in the folder ``figures``), and the verdict (printed on the
    run's output too)."""
    batch_paths, out, out_cusps, out_verdict, figure_dir = batches, table, cusps, verdict, figures
    geometries = {g.name: g for g in include}
    frame = pd.concat([pd.read_csv(p, dtype=str, keep_default_na=False) for p in batch_paths])
    frame = frame.reset_index(drop=True)
    write_table(out, frame[COLUMNS])
    # a design the batch could not study (its row says why): left out of the maximum
    failed: dict[str, str] = {r.geometry: "study: " + r.complete.split(": ", 1)[-1]
                              for r in frame.itertuples() if r.complete.startswith(FAILED)}
    frame = frame[~frame["complete"].str.startswith(FAILED)].reset_index(drop=True)
    if frame.empty:
        raise CertificationError("max-cusps: no geometry of the study could be studied: "
                                 + "; ".join(f"{n} ({why})" for n, why in failed.items()))
    frame["max_cusps"] = frame["max_cusps"].astype(int)
    top = int(frame["max_cusps"].max())
    best = frame[frame["max_cusps"] == top]
    rows, drawn = [], []
    for r in best.head(max_figures).itertuples(index=False):
        g = geometries.get(r.geometry) or Geometry.from_text(
            r.geometry, {k: getattr(r, k) for k in ("A2x", "A3x", "A3y", "d1", "d2", "d3")})
        rho1 = parse_decimal(r.best_rho1, "best_rho1")
        try:
            proving = prove_maximum(g, rho1, digits)
        except Rpr3algError as exc:
            failed[g.name] = f"proof: {failure_text(exc)}"
            print(f"max-cusps: {g.name} at rho1 = {r.best_rho1}: not proved ({failed[g.name]}); "
                  "the study goes on", file=sys.stderr, flush=True)
            continue
        for i, c in enumerate(proving):
            rows.append({"geometry": g.name, "rho1": r.best_rho1, "cusp": i + 1,
                         "alpha_deg": display(c.alpha_deg), "theta1_deg": display(c.theta1_deg),
                         "rho2": display(c.rho2), "rho3": display(c.rho3),
                         "multiplicity": c.multiplicity,
                         "rho2_ball": ball_text(c.rho2, 25), "rho3_ball": ball_text(c.rho3, 25)})
        stem = Path(figure_dir) / f"{g.name}_rho1_{r.best_rho1}"
        try:
            drawn += [str(p) for p in maximum_figure(g, rho1, proving, stem)]
        except Exception as exc:        # a picture: its failure costs the picture only
            for p in (stem.parent / f"{stem.name}.{ext}" for ext in FIGURE_EXTS):
                p.unlink(missing_ok=True)
            failed[g.name] = f"figure: {failure_text(exc)}"
            print(f"max-cusps: {g.name} at rho1 = {r.best_rho1}: figure not drawn "
                  f"({failed[g.name]}); the study goes on", file=sys.stderr, flush=True)
        print(f"max-cusps: {g.name} at rho1 = {r.best_rho1}: {len(proving)} certified cusps",
              file=sys.stderr, flush=True)
    write_table(out_cusps, pd.DataFrame(rows, columns=["geometry", "rho1", "cusp", "alpha_deg",
                                                       "theta1_deg", "rho2", "rho3",
                                                       "multiplicity", "rho2_ball",
                                                       "rho3_ball"]))
    proved = {name: int(sum(1 for x in rows if x["geometry"] == name)) for name in
              best["geometry"].head(max_figures) if not failed.get(name, "").startswith("proof")}
    line = (f"maximum-cusp study: {len(frame)} geometries, every count interval of rho1 in "
            f"[{frame['rho1_from'].iloc[0]}, {frame['rho1_to'].iloc[0]}] visited once "
            f"({int(frame['intervals'].astype(int).sum())} intervals); maximum {top} cusps in a "
            f"slice, reached by {len(best)} geometr{'y' if len(best) == 1 else 'ies'} ("
            + ", ".join(f"{n}: {k} certified cusps at rho1 = "
                        f"{best[best['geometry'] == n]['best_rho1'].iloc[0]}"
                        for n, k in proved.items())
            + "); " + (("MORE THAN EIGHT CUSPS FOUND AND PROVED"
                        if any(k == top for k in proved.values()) else
                        "MORE THAN EIGHT CUSPS FOUND (not proved by the exact pipeline)")
                       if top > 8 else
                       "no slice with more than eight cusps in the explored space")
            + f"; explored: {coverage(frame)}; counts complete by proof (no cusp outside Q "
            f"for every rho1 of the range) on {int(complete_by_proof(frame).sum())} of "
            f"{len(frame)} geometries")
    if any(k != top for k in proved.values()):
        line += " (WARNING: the exact pipeline disagrees with the sweep count on a best slice)"
    if failed:
        line += "; FAILED for " + "; ".join(f"{n} ({why})" for n, why in failed.items())
    write_atomic(out_verdict, line + "\n")
    write_sidecar(sidecar, "max_cusps", {"digits": digits},
                  inputs=batch_paths, outputs=[out, out_cusps, out_verdict, *drawn],
                  summary={"geometries": len(frame), "maximum": top, "proved": proved,
                           "failed": failed})
    print(line, flush=True)             # the verdict, on the terminal of the run
    return line


def complete_by_proof(frame):
    """The geometries whose counts are proved complete over the whole range."""
    return frame["complete"] == RangeCompleteness.PROVED


def coverage(frame) -> str:
    """What part of the design space a study covered (for its verdict)."""
    random_ = int(frame["geometry"].str.match(r"m\d+_\d+$").sum())
    ranges = ", ".join(f"{k} in [{lo:g}, {hi:g}]" for k, (lo, hi) in GEOMETRY_RANGES.items())
    return (f"{len(frame) - random_} named and {random_} random geometries (drawn with {ranges}), "
            "all slices of each in the range")


def maximum_figure(g: Geometry, rho1: Fraction, cusps, stem) -> list:
    """The joint slice of a geometry reaching the maximum: its singular curve and the cusps."""
    plt = mpl()
    curves = curves_table(trace_singular_curve(derived(g).F1, g, rho1), g, rho1)  # its tolerance
    fig = plt.figure(figsize=(9.0, 6.0))
    ax = fig.add_axes([0.08, 0.1, 0.58, 0.8])
    plot_joint_curves(ax, curves)
    r2 = [float(c.rho2.mid()) for c in cusps]
    r3 = [float(c.rho3.mid()) for c in cusps]
    circle_cusps(ax, r2, r3)
    for i, (x, y) in enumerate(zip(r2, r3), 1):
        ax.annotate(str(i), (x, y), xytext=(5, 5), textcoords="offset points",
                    color=CUSP_COLOUR, fontsize=8)
    _zoom_close_cusps(fig, ax, curves, r2, r3)
    ax.set_xlabel(r"$\rho_2$")
    ax.set_ylabel(r"$\rho_3$")
    ax.set_title(f"{g.name}: {len(cusps)} certified cusps at $\\rho_1 = {float(rho1):.12g}$",
                 fontsize=10)
    return save(fig, stem)


def _zoom_close_cusps(fig, ax, curves, r2: list[float], r3: list[float], limit: int = 2) -> None:
    """Insets on the closest pairs of cusps (closer than 2% of the picture, where they print as
    one), each at the scale of its pair: the closest first, then the next pair not already
    apart in an inset, so nested clusters get one inset per level."""
    span = max(float(np.ptp(curves["rho2"])), float(np.ptp(curves["rho3"])), 1e-9)
    pairs = sorted((math.hypot(r2[i] - r2[j], r3[i] - r3[j]), i, j)
                   for i in range(len(r2)) for j in range(i + 1, len(r2)))
    shown: list[tuple[float, float, float]] = []   # (x, y, half-width) of the insets
    for d, i, j in pairs:
        if d >= 0.02 * span or len(shown) >= limit:
            break
        cx, cy = (r2[i] + r2[j]) / 2, (r3[i] + r3[j]) / 2
        if any(abs(cx - x) < w and abs(cy - y) < w and d > w / 20 for x, y, w in shown):
            continue   # this pair is already told apart by an inset
        w = max(3 * d, 1e-7 * span)
        ins = fig.add_axes([0.74, 0.55 - 0.45 * len(shown), 0.24, 0.35])
        shown.append((cx, cy, w))
        plot_joint_curves(ins, curves, lw=1.0)
        circle_cusps(ins, r2, r3, s=80)
        inside = [k for k in range(len(r2)) if abs(r2[k] - cx) < w and abs(r3[k] - cy) < w]
        for k in inside:
            ins.annotate(str(k + 1), (r2[k], r3[k]), xytext=(4, 4), textcoords="offset points",
                         color=CUSP_COLOUR, fontsize=8)
        ins.set_xlim(cx - w, cx + w)
        ins.set_ylim(cy - w, cy + w)
        ins.set_title("zoom on " + ", ".join(str(k + 1) for k in inside), fontsize=8)
        ins.ticklabel_format(useOffset=False)
        ins.tick_params(labelsize=6)


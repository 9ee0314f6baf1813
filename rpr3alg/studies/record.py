"""Stages ``record-batch`` and ``record``: a search for the design and slice with most cusps.

The maximum-cusp study samples designs at random; this one climbs. Each batch draws its share
of seeded random start designs (and the named ones of the config), looks at each on a grid of
slices (a named start, typically a known record, on the widest slice of its certified maximum),
and climbs from its best start by a (1+1) evolution strategy in the five scale-free
design parameters ``(A2x, A3x, A3y, d2, d3) / d1`` and ``rho1 / d1`` (``d1`` held, the search
is in the start's units). A candidate is judged on certified slices (the kernel route of
:func:`rpr3alg.steps.pipeline.analyse_slice`, each cusp a triple root of the direct kinematics):
its objective is the certified count, and between counts a continuous surrogate climbs, how close
the nearest complex-conjugate pair of roots of ``Q(t)`` is to the real circle of ``theta1``
(a pair reaching it gives two more real roots, the way cusps are born). The merge takes the
best slice of all batches, gives its design's certified maximum over the ``rho1`` range from the
exact critical values (:func:`rpr3alg.studies.max_cusps.geometry_maximum`), proves that slice by
the full exact pipeline (paper route) and draws it.

The budget is a number of designs (deterministic: the same config, the same artifacts) and a
wall-time cap per batch job (a guard: a run it stops says so in its table and verdict).
"""
from __future__ import annotations

import math
import random
import sys
import time
from fractions import Fraction

import flint
import pandas as pd

from ..core.artifacts import write_atomic, write_sidecar, write_table
from ..core.balls import arb_q, ball_text, display, h_ball, working_digits
from ..core.errors import CertificationError, ConfigError, Rpr3algError
from ..core.exact import canonical_decimal, parse_decimal
from ..core.geometry import Geometry
from ..steps.pipeline import analyse_slice
from ..steps.roots import split_in_h
from ..plot import stem_of
from .max_cusps import failure_text, geometry_maximum, maximum_figure, prove_maximum
from .sampling import batch_pairs, random_geometry

#: the five scale-free design parameters (each over d1) and the slice's
SCALE_FREE = ("A2x", "A3x", "A3y", "d2", "d3")
POSITIVE = ("A2x", "A3y", "d2", "d3")
DECIMALS = 3            # decimals of the designs and slices the climb writes (exact text)
STEP_LIMITS = (0.002, 0.25)   # the strategy's step, in units of d1
Q_DEGREE = 24           # degree of Q in tan(theta1/2): the bound of the cusps of a slice
COLUMNS = ["batch", "design", "phase", "parent", "A2x", "A3x", "A3y", "d1", "d2", "d3",
           "rho1", "cusps", "surrogate", "accepted", "step"]


# --- the surrogate ------------------------------------------------------------------------------

def complex_gap(coeffs: list) -> float:
    """How far the nearest non-real root of the polynomial ``sum coeffs[k] t^k`` (``t =
    tan(theta1/2)``, real coefficients as arb or rationals) lies from the real circle of
    ``theta1``: the smallest ``|Im theta1|`` of a non-real root, ``theta1 = 2 atan t`` (scale
    free, and finite for roots near ``t = infinity``); ``inf`` if every root is real."""
    with working_digits(max(30, flint.ctx.dps)):
        p = flint.acb_poly([flint.acb(c if isinstance(c, flint.arb) else arb_q(Fraction(c)))
                            for c in coeffs])
        zs = p.roots(tol=flint.arb(10) ** -20, maxprec=4 * flint.ctx.prec)
    gaps = []
    for z in zs:
        x, y = float(z.real.mid()), abs(float(z.imag.mid()))
        if z.imag.contains(0) and y < 1e-12:
            continue                   # a real root (or one the balls cannot tell from it)
        # Im(2 atan(x + iy)) = (1/2) log((x^2 + (y+1)^2) / (x^2 + (y-1)^2))
        gaps.append(0.5 * math.log((x * x + (y + 1) ** 2) / (x * x + (y - 1) ** 2)))
    return min(gaps, default=math.inf)


def surrogate(cusps: int, gap: float) -> float:
    """The climb's objective: the certified count, plus a term in ``[0, 1)`` growing as the
    nearest complex pair of roots of ``Q`` nears the real circle (``gap`` of
    :func:`complex_gap`): monotone in the count first, then in the closeness."""
    return cusps + (0.0 if math.isinf(gap) else 1.0 / (1.0 + gap))


def slice_value(g: Geometry, rho1: Fraction, digits: int) -> tuple[int, float] | None:
    """The certified cusp count of the slice ``rho1`` of ``g`` (kernel route) and its
    surrogate; None where the slice cannot be decided (the climb steps over it)."""
    try:
        res = analyse_slice(g, rho1, route="kernel", digits=digits)
        count = len(res.cusps)
        with working_digits(digits):
            e, o = split_in_h(res.Q, g.h2)
            h = h_ball(g.h2)
            n = max(e.degree(), o.degree()) + 1
            ce = [arb_q(Fraction(int(c.p), int(c.q))) for c in e.coeffs()] + [flint.arb(0)] * n
            co = [arb_q(Fraction(int(c.p), int(c.q))) for c in o.coeffs()] + [flint.arb(0)] * n
            gap = complex_gap([ce[k] + h * co[k] for k in range(n)])
    except (Rpr3algError, ValueError) as exc:
        print(f"record: {g.name} at rho1 = {canonical_decimal(rho1)}: slice skipped "
              f"({failure_text(exc)})", file=sys.stderr, flush=True)
        return None
    return count, round(surrogate(count, gap), 12)


# --- the search ---------------------------------------------------------------------------------

def _decimal(x: float) -> str:
    return canonical_decimal(Fraction(f"{x:.{DECIMALS}f}"))


def scaled_design(name: str, d1: Fraction, x: dict[str, float]) -> Geometry | None:
    """The design of scale-free parameters ``x`` (each over ``d1``) at ``d1``, as decimals of
    :data:`DECIMALS` digits; None where it is no manipulator (a triangle that does not close,
    a collinear base, a length not positive)."""
    vals = {k: _decimal(x[k] * float(d1)) for k in SCALE_FREE}
    if any(Fraction(vals[k]) <= 0 for k in POSITIVE):
        return None
    try:
        return Geometry.from_text(name, {**vals, "d1": canonical_decimal(d1)})
    except ConfigError:
        return None


def scale_free(g: Geometry) -> dict[str, float]:
    v = g.values()
    return {k: float(v[k] / v["d1"]) for k in SCALE_FREE}


def slice_grid(start: Fraction, stop: Fraction, n: int) -> list[Fraction]:
    """``n`` slices in the middle of ``n`` equal cells of ``[start, stop]``, as decimals."""
    return sorted({Fraction(_decimal(float(start + (stop - start) * (2 * k + 1) / (2 * n))))
                   for k in range(n)})


def best_slice(g: Geometry, rho1s: list[Fraction], digits: int):
    """The best ``(surrogate, cusps, rho1)`` of ``g`` over ``rho1s`` (the first on ties);
    None if no slice was decided."""
    best = None
    for r in rho1s:
        v = slice_value(g, r, digits)
        if v is not None and (best is None or v[1] > best[0]):
            best = (v[1], v[0], r)
    return best


def named_slice(g: Geometry, start: Fraction, stop: Fraction, digits: int,
                grid: list[Fraction]) -> list[Fraction]:
    """The slice a named start (a known record) is climbed from: the widest interval of its
    certified maximum over ``[start, stop]`` (exact critical values), else ``grid``."""
    try:
        return [parse_decimal(geometry_maximum(g, start, stop, digits)["best_rho1"], "rho1")]
    except Rpr3algError as exc:
        print(f"record: {g.name}: no certified maximum ({failure_text(exc)}); a grid of slices "
              "instead", file=sys.stderr, flush=True)
        return grid


def _row(batch: int, g: Geometry, phase: str, parent: str, found, accepted: bool,
         step: float) -> dict:
    sur, cusps, rho1 = found if found else ("", "", "")
    return {"batch": batch, "design": g.name, "phase": phase, "parent": parent,
            **{k: canonical_decimal(v) for k, v in g.values().items()},
            "rho1": canonical_decimal(rho1) if found else "", "cusps": cusps,
            "surrogate": f"{sur:.9f}" if found else "", "accepted": accepted,
            "step": f"{step:.6g}"}


def search(seed: int, starts: int, include: list[Geometry], rho1_range: tuple[Fraction, ...],
           designs: int, minutes: float, slices: int, step: Fraction, batch: int,
           batches: int, digits: int) -> tuple[list[dict], str]:
    """The rows of the designs tried by batch ``batch`` and why it stopped (``designs`` or
    ``wall-time``): its share of the starts, then a climb from its best start."""
    start, stop = rho1_range
    rng = random.Random(seed)
    pool = list(include) + [random_geometry(rng, f"rec{seed}_{i}") for i in range(starts)]
    mine = batch_pairs(pool, batch, batches)
    named = set(include)
    budget = len(batch_pairs(list(range(designs)), batch, batches))
    deadline = time.monotonic() + 60 * minutes
    rows: list[dict] = []
    grid = slice_grid(start, stop, slices)
    best = None                    # (surrogate, cusps, rho1, geometry)
    stopped = "designs"
    for g in mine:
        if len(rows) >= budget or time.monotonic() > deadline:
            stopped = "designs" if len(rows) >= budget else "wall-time"
            break
        found = best_slice(g, named_slice(g, start, stop, digits, grid) if g in named else grid,
                           digits)
        rows.append(_row(batch, g, "start", "", found, True, 0.0))
        if found and (best is None or found[0] > best[0]):
            best = (*found, g)
        print(f"record batch {batch}: start {len(rows)}/{len(mine)} {g.name}: "
              f"{found[1] if found else '-'} cusps at rho1 = "
              f"{canonical_decimal(found[2]) if found else '-'}", file=sys.stderr, flush=True)
    if best is None:
        return rows, stopped
    # the climb: a (1+1) strategy, its step grown on success and shrunk on failure
    crng = random.Random(seed * 1_000_003 + batch)
    sur, cusps, rho1, g = best
    d1 = g.values()["d1"]
    x, r = scale_free(g), float(rho1 / d1)
    sigma = float(step)
    k = 0
    while len(rows) < budget:
        if time.monotonic() > deadline:
            stopped = "wall-time"
            break
        k += 1
        y = {p: x[p] + sigma * crng.gauss(0.0, 1.0) for p in SCALE_FREE}
        ry = r + sigma * crng.gauss(0.0, 1.0)
        cand = scaled_design(f"rec{seed}b{batch}_{k}", d1, y)
        if cand is None:
            sigma = max(STEP_LIMITS[0], sigma * 0.8)
            continue                   # no manipulator: not a design tried
        near = [Fraction(_decimal((ry + j * sigma / 2) * float(d1))) for j in (-1, 0, 1)]
        near = sorted({q for q in near if start <= q <= stop})
        found = best_slice(cand, near, digits) if near else None
        ok = found is not None and found[0] > sur
        rows.append(_row(batch, cand, "climb", g.name, found, ok, sigma))
        if ok:
            sur, cusps, rho1, g = (*found, cand)
            x, r = y, float(rho1 / d1)
            sigma = min(STEP_LIMITS[1], sigma * 1.5)
        else:
            sigma = max(STEP_LIMITS[0], sigma * 0.8)
        print(f"record batch {batch}: design {len(rows)}/{budget} {cand.name}: "
              f"{found[1] if found else '-'} cusps (surrogate {found[0] if found else '-'}); "
              f"best {cusps} cusps, {g.name} at rho1 = {canonical_decimal(rho1)}; "
              f"step {sigma:.4g}", file=sys.stderr, flush=True)
    return rows, stopped


def run_record_batch(seed: int, starts: int, include: list[Geometry],
                     rho1_range: tuple[Fraction, ...], designs: int, minutes: int, slices: int,
                     step: Fraction, batch: int, batches: int, digits: int, table: str,
                     sidecar: str) -> dict:
    """The stage ``record_batch``: the designs batch ``batch`` tries, one row each."""
    rows, stopped = search(seed, starts, include, rho1_range, designs, minutes, slices, step,
                           batch, batches, digits)
    write_table(table, pd.DataFrame(rows, columns=COLUMNS))
    write_sidecar(sidecar, "record", {"seed": seed, "starts": starts,
                                      "named": [g.name for g in include],
                                      "from": str(rho1_range[0]), "to": str(rho1_range[1]),
                                      "designs": designs, "minutes": minutes, "slices": slices,
                                      "step": str(step), "batch": batch, "batches": batches,
                                      "digits": digits},
                  outputs=[table], summary={"designs": len(rows), "stopped_by": stopped})
    return {"designs": len(rows), "stopped_by": stopped}


# --- the merge ----------------------------------------------------------------------------------

UPPER_BOUND = (f"at most {Q_DEGREE} cusps in a slice: each cusp is a real root of Q, of degree "
               f"{Q_DEGREE} in tan(theta1/2) (theta1 = 180 degrees counted as a root at "
               "infinity), and the non-real roots come in conjugate pairs, so counts are even; "
               "no symmetry of a general design halves it (the reflections of the plane map a "
               "design to its mirror, another design, unless the base or the platform is flat)")


def best_row(frame: pd.DataFrame) -> pd.Series:
    """The design and slice with most certified cusps, then the highest surrogate, then the
    first in batch order."""
    done = frame[frame["cusps"] != ""].copy()
    if done.empty:
        raise CertificationError("record: no design of the search has a decided slice")
    done["_c"] = done["cusps"].astype(int)
    done["_s"] = done["surrogate"].astype(float)
    return done.sort_values(["_c", "_s"], ascending=False, kind="stable").iloc[0]


def run(batches: list[str], rho1_range: tuple[Fraction, ...], digits: int, table: str,
        cusps: str, verdict: str, png: str, svg: str, pdf: str, sidecar: str) -> str:
    """The stage ``record``: the designs tried, the best slice proved and drawn, the verdict."""
    frame = pd.concat([pd.read_csv(p, dtype=str, keep_default_na=False) for p in batches])
    frame = frame.reset_index(drop=True)
    write_table(table, frame[COLUMNS])
    b = best_row(frame)
    g = Geometry.from_text(b["design"], {k: b[k] for k in ("A2x", "A3x", "A3y", "d1", "d2",
                                                           "d3")})
    rho1 = parse_decimal(b["rho1"], "rho1")
    start, stop = rho1_range
    print(f"record: best {b['cusps']} cusps, {g.name} at rho1 = {b['rho1']}; its maximum over "
          f"rho1 from the exact critical values", file=sys.stderr, flush=True)
    gm = geometry_maximum(g, start, stop, digits)
    # the design's maximum may sit on another slice than the one the climb found
    at = parse_decimal(gm["best_rho1"], "best_rho1") if gm["max_cusps"] > int(b["cusps"]) \
        else rho1
    proving = prove_maximum(g, at, max(digits, 40))
    rows = [{"design": g.name, "rho1": canonical_decimal(at), "cusp": i + 1,
             "alpha_deg": display(c.alpha_deg), "theta1_deg": display(c.theta1_deg),
             "rho2": display(c.rho2), "rho3": display(c.rho3), "multiplicity": c.multiplicity,
             "rho2_ball": ball_text(c.rho2, 25), "rho3_ball": ball_text(c.rho3, 25)}
            for i, c in enumerate(proving)]
    write_table(cusps, pd.DataFrame(rows, columns=["design", "rho1", "cusp", "alpha_deg",
                                                   "theta1_deg", "rho2", "rho3", "multiplicity",
                                                   "rho2_ball", "rho3_ball"]))
    drawn = maximum_figure(g, at, proving, stem_of(png, svg, pdf))
    tried = len(frame)
    starts = int((frame["phase"] == "start").sum())
    agree = len(proving) == max(gm["max_cusps"], int(b["cusps"])) and \
        all(c.multiplicity == 3 for c in proving)
    values = ", ".join(f"{k} = {canonical_decimal(v)}" for k, v in g.values().items())
    line = (f"record search: {tried} designs tried ({starts} starts, {tried - starts} by the "
            f"climb) in {len(batches)} batch(es); best design {g.name} ({values}) at rho1 = "
            f"{canonical_decimal(at)}: {len(proving)} certified cusps, proved by the exact "
            f"pipeline (paper route, each a triple root of the direct kinematics); its maximum "
            f"over rho1 in [{canonical_decimal(start)}, {canonical_decimal(stop)}] from the "
            f"exact critical values: {gm['max_cusps']} (counts {gm['counts_seen']}; "
            f"{gm['complete']})"
            + ("" if at == rho1 else f", above the {b['cusps']} of the slice the search found "
               f"(rho1 = {b['rho1']})")
            + f"; upper bound: {UPPER_BOUND}; figure: {png}")
    if not agree:
        line += " (WARNING: the exact pipeline disagrees with the search's count)"
    write_atomic(verdict, line + "\n")
    write_sidecar(sidecar, "record", {"digits": digits, "from": str(start), "to": str(stop)},
                  inputs=batches, outputs=[table, cusps, verdict, *drawn],
                  summary={"designs": tried, "best": g.name, "rho1": canonical_decimal(at),
                           "cusps": len(proving), "design_maximum": gm["max_cusps"],
                           "upper_bound": Q_DEGREE, "agree": agree})
    print(line, flush=True)
    return line

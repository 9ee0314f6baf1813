"""Stages ``design_map_batch``, ``design_map_boundaries`` and ``design_map``: which designs of a
family are cuspidal, and how many cusps their slices reach.

The paper closes on two design observations: "the maximum number of cusps depends on the
manipulator geometry" and "no manipulators were found with more than eight cusp points". A
design map varies one or two design parameters (of ``A2x, A3x, A3y, d1, d2, d3``; the others
those of a base geometry) over a grid. For each design it gives the largest number of cusps of
its slices ``rho1`` in a range, from the exact critical values of
:func:`rpr3alg.studies.max_cusps.geometry_maximum` (each interval of constant count visited once,
by one certified slice: the maximum is a proof, not a sample), the ``rho1`` interval where it is
reached, whether the design is cuspidal anywhere in the range (it can change assembly mode
without a singularity), and the range proof's verdict (no cusp outside ``Q``).

A design of the grid whose platform cannot close (triangle inequality) or whose base points
coincide or are collinear is a *hole* of the map, labelled with its reason, not a failure of the
run; a design whose analysis fails is recorded with its error and the map goes on.

Where two neighbouring designs of the grid differ (their maximum counts, or a design and a
hole), the boundary between them is located by bisection on the varied parameter, at exact
rational points, to a relative tolerance (``1e-6`` by default): the two designs that end the
bisection are certified like every design of the grid, so the boundary lies in an interval
whose two ends are proved to have the two counts. (The maximum of a design is not monotone in
the parameter: a bisection finds *a* change in the interval, and says so when the midpoint's
count is neither side's.)

The grid's designs run as batches of jobs (``design_map_batch``), the boundaries too
(``design_map_boundaries``, which read the whole grid), so that a cluster profile spreads a
large map; ``design_map`` merges them into ``map.csv``, ``boundaries.csv``, the figure and the
verdict (the summary of ``map.json``).
"""
from __future__ import annotations

import sys
from collections import Counter
from fractions import Fraction
from pathlib import Path

from ..core.artifacts import read_table, write_sidecar, write_table
from ..core.checks import DesignAxis, DesignMap, whole_number
from ..core.errors import ArtifactError, GeometryError, Rpr3algError
from ..core.exact import canonical_decimal, exact_text, fraction_text
from ..core.geometry import PARAMETERS, Geometry
from ..core.verdicts import RangeCompleteness
from ..studies.max_cusps import failure_text, geometry_maximum
from ..studies.sampling import batch_pairs
from ..workflow.stages import decimal

ANALYSED, HOLE, FAILED = "analysed", "hole", "failed"     # a design's status on the map
STATUSES = (ANALYSED, HOLE, FAILED)
LOCATED, UNDECIDED = "located", "undecided"                # a boundary's status
MAX_BISECTIONS = 200        # a relative tolerance of 1e-12 needs about 40 halvings


def read_design_map(entry: dict) -> DesignMap:
    """The map of a stage's JSON (:meth:`DesignMap.as_json`)."""
    g = entry["geometry"]
    base = Geometry.from_text(g["name"], {k: decimal(g[k]) for k in PARAMETERS})
    axes = tuple(DesignAxis(n, decimal(lo), decimal(hi), int(c))
                 for n, lo, hi, c in entry["vary"])
    return DesignMap(entry["name"], base, axes, decimal(entry["rho1"][0]),
                     decimal(entry["rho1"][1]), decimal(entry["tolerance"]),
                     bool(entry["boundaries"]), int(entry["digits"]))


# --- one design ------------------------------------------------------------------------------

def design_geometry(m: DesignMap, values: dict[str, Fraction], label: str) -> Geometry:
    """The design of the map with the varied parameters at ``values`` (the others the base's);
    raises :class:`GeometryError` for a design that cannot be a manipulator (a hole)."""
    return Geometry(label, **{**m.base.values(), **values})


def hole_reason(exc: GeometryError) -> str:
    """Why a design is a hole, without the config key of its name.

    >>> hole_reason(GeometryError("geometries.x.d2", "40", "violates the triangle inequality"))
    'd2 = 40 violates the triangle inequality'
    """
    return f"{exc.key.rsplit('.', 1)[-1]} = {exc.value} {exc.rule}"


def classify(m: DesignMap, values: dict[str, Fraction], label: str) -> dict:
    """One design of the map analysed: its status (analysed, a hole with its reason, or a
    failure with its error), its maximum number of cusps over ``[m.start, m.stop]``, the
    interval of ``rho1`` where it is reached, cuspidal or not, the range proof's verdict."""
    try:
        g = design_geometry(m, values, label)
    except GeometryError as exc:
        return {"status": HOLE, "note": hole_reason(exc)}
    try:
        r = geometry_maximum(g, m.start, m.stop, m.digits)
    except Rpr3algError as exc:
        return {"status": FAILED, "note": failure_text(exc)}
    return {"status": ANALYSED, "max_cusps": r["max_cusps"], "rho1_lo": r["best_rho1_lo"],
            "rho1_hi": r["best_rho1_hi"], "best_rho1": r["best_rho1"],
            "cuspidal": str(r["max_cusps"] > 0).lower(), "complete": r["complete"],
            "counts_seen": r["counts_seen"], "intervals": r["intervals"],
            "critical_values": r["critical_values"],
            # a degenerate design (congruent base and platform) is analysed on its reduced
            # polynomials: the map says so
            "note": f"degenerate: {r['degenerate']}" if r.get("degenerate") else ""}


def map_class(row: dict) -> str:
    """What a boundary separates: a design's maximum count, ``hole``, or empty (a failed
    design, which bounds nothing)."""
    if row["status"] == ANALYSED:
        return str(row["max_cusps"])
    return HOLE if row["status"] == HOLE else ""


def map_columns(m: DesignMap) -> list[str]:
    """The columns of ``map.csv``: the grid index and each varied parameter (exact text and
    float), then what the design's analysis gives."""
    index = ["i", "j"][:len(m.axes)]
    params = [c for a in m.axes for c in (a.name, f"{a.name}_float")]
    return index + params + ["status", "max_cusps", "rho1_lo", "rho1_hi", "best_rho1",
                             "cuspidal", "complete", "counts_seen", "intervals",
                             "critical_values", "note"]


def _label(m: DesignMap, index: tuple[int, ...]) -> str:
    return "_".join([m.name, *map(str, index)])


def _cell_row(m: DesignMap, index: tuple[int, ...], values: dict[str, Fraction]) -> dict:
    row = dict(zip(("i", "j"), index))
    for a in m.axes:
        row[a.name], row[f"{a.name}_float"] = fraction_text(values[a.name]), float(values[a.name])
    return {**row, **classify(m, values, _label(m, index))}


def design_map_rows(m: DesignMap, batch: int = 0, batches: int = 1) -> list[dict]:
    """The rows of ``map.csv`` of batch ``batch`` (a contiguous share of the grid)."""
    cells = batch_pairs(m.cells(), batch, batches)
    rows = []
    for k, (index, values) in enumerate(cells, 1):
        rows.append(_cell_row(m, index, values))
        r = rows[-1]
        print(f"design map {m.name} batch {batch}: design {k}/{len(cells)} "
              + ", ".join(f"{a.name} = {exact_text(values[a.name])}"
                          for a in m.axes)
              + f": {r['status']}" + (f", {r['max_cusps']} cusps at most"
                                      if r["status"] == ANALYSED else f" ({r['note']})"),
              file=sys.stderr, flush=True)
    return rows


# --- boundaries --------------------------------------------------------------------------------

def differing_edges(m: DesignMap, rows: list[dict]) -> list[tuple[int, tuple[int, ...]]]:
    """The pairs of neighbouring designs of the grid whose classes (:func:`map_class`) differ,
    both known: ``(axis, index of the lower design)``, in order."""
    by_index = {tuple(int(r[c]) for c in ("i", "j")[:len(m.axes)]): r for r in rows}
    out = []
    for index in sorted(by_index):
        for k in range(len(m.axes)):
            nb = index[:k] + (index[k] + 1,) + index[k + 1:]
            if nb in by_index:
                a, b = map_class(by_index[index]), map_class(by_index[nb])
                if a and b and a != b:
                    out.append((k, index))
    return out


def locate_boundary(m: DesignMap, axis: int, values: dict[str, Fraction], lo: Fraction,
                    hi: Fraction, class_lo: str, class_hi: str,
                    known: tuple[tuple[Fraction, Fraction], ...] = ()) -> dict:
    """The boundary between the designs at ``lo`` and ``hi`` of axis ``axis`` (the other
    varied parameters at ``values``), of classes ``class_lo`` and ``class_hi``, by bisection
    to the map's relative tolerance; each point is classified as a design of the grid.
    ``known``: ``(value, width)`` of the ends already analysed (the width of the rho1 interval
    where their maximum holds), to start the extrapolation."""
    name = m.axes[axis].name
    scale = max(abs(lo), abs(hi)) or (m.axes[axis].hi - m.axes[axis].lo)
    steps, note, status = 0, "", LOCATED
    # the width of the rho1 interval of the larger count, on its side: where two critical
    # values of rho1 meet it vanishes like a square root, so its square is extrapolated to
    # zero (a guess, then a point just past it): every point evaluated narrows the bracket
    # by its certified class, so a wrong guess costs one analysis and never the answer
    larger = _larger(class_lo, class_hi)
    widths = [w for w in known if w[0] == (lo if class_lo == larger else hi)]   # its grid end
    pending: Fraction | None = None
    halve = False               # after a guess that did not close the bracket: halve once
    while hi - lo > m.tolerance * scale:
        if steps == MAX_BISECTIONS:
            status, note = UNDECIDED, f"stopped after {MAX_BISECTIONS} halvings"
            break
        guess = None if pending is not None or halve else \
            _guess(widths, lo, hi, m.tolerance * scale / 4)
        halve = pending is not None
        x = pending if pending is not None else guess or (lo + hi) / 2
        r = classify(m, {**values, name: x}, f"{m.name}_bisect")
        steps += 1
        c = map_class(r)
        if not c:
            status, note = UNDECIDED, f"the design at {name} = {fraction_text(x)} failed: " \
                + r["note"]
            break
        if c not in (class_lo, class_hi):   # a third count between: the boundary of lo's side
            note = f"a design of class {c} lies between (another boundary beyond)"
            hi, class_hi, widths = x, c, []
            larger = _larger(class_lo, class_hi)
        elif c == class_lo:
            lo = x
        else:
            hi = x
        if c == larger and r.get("rho1_lo") and pending is None:
            widths.append((x, Fraction(r["rho1_hi"]) - Fraction(r["rho1_lo"])))
        # after a guess, a point just past it toward the other side: the bracket closes if
        # the guess was right
        pending = None
        if guess is not None:
            nxt = x + m.tolerance * scale / 2 if c == class_lo else x - m.tolerance * scale / 2
            pending = nxt if lo < nxt < hi else None
        scale = max(abs(lo), abs(hi)) or scale
    return {"parameter": name, "lo": fraction_text(lo), "hi": fraction_text(hi),
            "lo_float": float(lo), "hi_float": float(hi), "class_lo": class_lo,
            "class_hi": class_hi, "bisections": steps, "status": status, "note": note}


def _larger(a: str, b: str) -> str:
    """The class of the larger count (a hole counts as none)."""
    key = lambda c: -1 if c == HOLE else int(c)          # noqa: E731
    return max(a, b, key=key)


def _guess(widths: list[tuple[Fraction, Fraction]], lo: Fraction, hi: Fraction,
           within: Fraction) -> Fraction | None:
    """Where the square of the width vanishes, extrapolated from its last two values, if that
    falls strictly inside ``(lo, hi)`` (as a dyadic rational within ``within`` of it); None
    otherwise (bisect)."""
    if len(widths) < 2:
        return None
    (x1, w1), (x2, w2) = widths[-2:]
    if x1 == x2 or w1 == w2:
        return None
    g = x2 + (x2 - x1) * w2 ** 2 / (w1 ** 2 - w2 ** 2)
    if not lo < g < hi:
        return None
    k = 1
    while abs(Fraction(round(g * 2 ** k), 2 ** k) - g) > within:
        k += 1
    y = Fraction(round(g * 2 ** k), 2 ** k)
    return y if lo < y < hi else None


BOUNDARY_COLUMNS = ["i", "j", "parameter", "lo", "hi", "lo_float", "hi_float", "class_lo",
                    "class_hi", "bisections", "status", "note"]


def boundary_rows(m: DesignMap, rows: list[dict], batch: int = 0, batches: int = 1
                  ) -> list[dict]:
    """The located boundaries of batch ``batch`` (a contiguous share of the differing edges
    of the grid ``rows``): one row each, ``i, j`` the lower design of the edge."""
    if not m.boundaries:
        return []
    cells = dict(m.cells())
    by_index = {tuple(int(r[c]) for c in ("i", "j")[:len(m.axes)]): r for r in rows}
    edges = batch_pairs(differing_edges(m, rows), batch, batches)
    out = []
    for n, (axis, index) in enumerate(edges, 1):
        nb = index[:axis] + (index[axis] + 1,) + index[axis + 1:]
        name = m.axes[axis].name
        values = cells[index]
        ends = (by_index[index], by_index[nb])
        known = tuple((cells[ix][name], Fraction(r["rho1_hi"]) - Fraction(r["rho1_lo"]))
                      for ix, r in zip((index, nb), ends) if r.get("rho1_lo"))
        row = locate_boundary(m, axis, values, values[name], cells[nb][name],
                              map_class(ends[0]), map_class(ends[1]), known)
        out.append({**dict(zip(("i", "j"), index)), **row})
        print(f"design map {m.name} boundaries batch {batch}: {n}/{len(edges)} {name} in "
              f"[{row['lo_float']:.9g}, {row['hi_float']:.9g}] ({row['class_lo']} | "
              f"{row['class_hi']}, {row['bisections']} bisections, {row['status']})",
              file=sys.stderr, flush=True)
    return out


# --- the verdict and the figure ----------------------------------------------------------------

def verdict(m: DesignMap, rows: list[dict], bounds: list[dict]) -> dict:
    """What the map says, for ``map.json`` and the notebook."""
    analysed = [r for r in rows if r["status"] == ANALYSED]
    counts = Counter(int(r["max_cusps"]) for r in analysed)
    proved = sum(1 for r in analysed if r["complete"] == RangeCompleteness.PROVED)
    top = max(counts) if counts else None
    best = [r for r in analysed if int(r["max_cusps"]) == top]
    base = {a.name: getattr(m.base, a.name) for a in m.axes}
    on_grid = [r for r in rows if all(decimal(r[a.name]) == base[a.name] for a in m.axes)]
    text = (f"design map {m.name}: {len(rows)} designs of {m.base.name} varying "
            + " and ".join(f"{a.name} in [{exact_text(a.lo)}, "
                           f"{exact_text(a.hi)}] ({a.count})" for a in m.axes)
            + f", rho1 in [{canonical_decimal(m.start)}, {canonical_decimal(m.stop)}]: "
            f"{len(analysed)} analysed, {len(rows) - len(analysed) - _n(rows, FAILED)} holes, "
            f"{_n(rows, FAILED)} failed; "
            + (f"maximum {top} cusps (at {len(best)} design{'s' * (len(best) != 1)}); "
               f"cuspidal: {sum(1 for r in analysed if r['cuspidal'] == 'true')}, "
               f"non-cuspidal: {counts.get(0, 0)}; counts complete by proof on {proved} of "
               f"{len(analysed)}" if analysed else "no design analysed")
            + (f"; {sum(1 for b in bounds if b['status'] == LOCATED)} of {len(bounds)} "
               f"boundaries located to a relative {float(m.tolerance):g}" if m.boundaries
               else "; boundaries not located (boundaries: false)"))
    return {"designs": len(rows), "analysed": len(analysed),
            "holes": _n(rows, HOLE), "failed": _n(rows, FAILED),
            "counts": {str(k): counts[k] for k in sorted(counts)},
            "maximum": top, "cuspidal": sum(1 for r in analysed if r["cuspidal"] == "true"),
            "complete_by_proof": proved,
            "boundaries": len(bounds),
            "boundaries_located": sum(1 for b in bounds if b["status"] == LOCATED),
            "base_design": on_grid[0] if on_grid else None, "verdict": text}


def _n(rows: list[dict], status: str) -> int:
    return sum(1 for r in rows if r["status"] == status)


def draw(m: DesignMap, rows: list[dict], bounds: list[dict], stem: Path) -> list[Path]:
    """The design plane (or line) coloured by the maximum number of cusps: non-cuspidal
    designs hatched, holes grey with their reason in the legend, failed designs crossed, the
    base design starred, the located boundaries dotted."""
    import numpy as np
    from ..plot import mpl, save
    plt = mpl()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    analysed = [int(r["max_cusps"]) for r in rows if r["status"] == ANALYSED]
    top = max(analysed, default=0)
    levels = list(range(0, top + 3, 2))               # cusp counts are even
    cmap = ListedColormap(plt.get_cmap("viridis")(np.linspace(0.1, 0.95, len(levels) - 1)))
    norm = BoundaryNorm([x - 1 for x in levels], cmap.N)
    fig, ax = plt.subplots(figsize=(7.2, 5.6) if len(m.axes) == 2 else (7.2, 3.4))
    a0 = m.axes[0]
    x = [float(v) for v in a0.values()]
    base = [float(getattr(m.base, a.name)) for a in m.axes]
    legend = []
    if len(m.axes) == 2:
        a1 = m.axes[1]
        y = [float(v) for v in a1.values()]
        grid = np.full((a0.count, a1.count), np.nan)
        kind = np.zeros((a0.count, a1.count), dtype=int)      # 0 analysed, 1 hole, 2 failed
        for r in rows:
            i, j = int(r["i"]), int(r["j"])
            if r["status"] == ANALYSED:
                grid[i, j] = int(r["max_cusps"])
            kind[i, j] = STATUSES.index(r["status"])
        mesh = ax.pcolormesh(_edges(x), _edges(y), grid.T, cmap=cmap, norm=norm,
                             shading="flat")
        for status, style in ((HOLE, dict(color="0.8", hatch="xx")),
                              (FAILED, dict(color="tab:red", hatch="++"))):
            mask = np.where(kind == STATUSES.index(status), 1.0, np.nan)
            if np.isfinite(mask).any():
                ax.pcolor(_edges(x), _edges(y), mask.T, cmap=ListedColormap([style["color"]]),
                          hatch=style["hatch"], edgecolor="0.5", linewidth=0)
                legend.append(Patch(facecolor=style["color"], hatch=style["hatch"],
                                    edgecolor="0.5", label=_status_label(rows, status)))
        zero = np.where(grid == 0, 1.0, np.nan)
        if np.isfinite(zero).any():
            ax.pcolor(_edges(x), _edges(y), zero.T, cmap=ListedColormap(["none"]),
                      hatch="//", edgecolor="white", linewidth=0)
            legend.append(Patch(facecolor=cmap(0), hatch="//", edgecolor="white",
                                label="non-cuspidal (no cusp in the range)"))
        for b in bounds:
            if b["status"] != LOCATED:
                continue
            mid = (b["lo_float"] + b["hi_float"]) / 2
            i, j = int(b["i"]), int(b["j"])
            px, py = (mid, y[j]) if b["parameter"] == a0.name else (x[i], mid)
            ax.plot(px, py, ".", color="k", ms=2.5, zorder=4)
        if bounds:
            legend.append(plt.Line2D([], [], marker=".", ls="", color="k",
                                     label="boundary (bisection)"))
        ax.set_ylabel(a1.name)
        ax.plot(*base, marker="*", ms=16, color="tab:orange", mec="k", ls="", zorder=5)
        legend.append(plt.Line2D([], [], marker="*", ms=12, color="tab:orange", mec="k", ls="",
                                 label=f"base design ({m.base.name})"))
        cb = fig.colorbar(mesh, ax=ax, ticks=levels[:-1])
        cb.set_label("maximum number of cusps over the rho1 range")
    else:
        ys = [int(r["max_cusps"]) if r["status"] == ANALYSED else np.nan for r in
              sorted(rows, key=lambda r: int(r["i"]))]
        ax.step(x, ys, where="mid", color="tab:blue")
        ax.scatter(x, ys, c=[cmap(norm(v)) if np.isfinite(v) else "none" for v in ys], s=18,
                   zorder=3)
        for r in rows:
            if r["status"] != ANALYSED:
                xi = float(r[f"{a0.name}_float"])
                ax.axvspan(xi - _half(x), xi + _half(x), color="0.85" if r["status"] == HOLE
                           else "tab:red", alpha=0.6, lw=0)
        for b in bounds:
            if b["status"] == LOCATED:
                ax.axvline((b["lo_float"] + b["hi_float"]) / 2, color="k", lw=0.6, ls=":")
        ax.axvline(base[0], color="tab:orange", lw=1.5)
        ax.set_ylabel("maximum number of cusps")
        ax.set_yticks(levels[:-1])
        legend += [plt.Line2D([], [], color="tab:orange", label=f"base design "
                              f"({m.base.name})")]
        for status in (HOLE, FAILED):
            if any(r["status"] == status for r in rows):
                legend.append(Patch(color="0.85" if status == HOLE else "tab:red", alpha=0.6,
                                    label=_status_label(rows, status)))
    ax.set_xlabel(a0.name)
    ax.set_title(f"design map {m.name}: maximum cusps of the slices rho1 in "
                 f"[{canonical_decimal(m.start)}, {canonical_decimal(m.stop)}]", fontsize=10)
    ax.legend(handles=legend, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14),
              ncol=2, frameon=False)
    return save(fig, stem)


def _edges(v: list[float]) -> list[float]:
    """Cell edges around grid values (half a step beyond each end)."""
    h = _half(v)
    return [v[0] - h] + [(a + b) / 2 for a, b in zip(v, v[1:])] + [v[-1] + h]


def _half(v: list[float]) -> float:
    return (v[1] - v[0]) / 2 if len(v) > 1 else 0.5


def _status_label(rows: list[dict], status: str) -> str:
    """The legend's text of the holes (or failures): the reasons met, the commonest first."""
    reasons = Counter(r["note"].split(" = ", 1)[0] + " " + _reason(r["note"])
                      for r in rows if r["status"] == status)
    what = "hole (not a manipulator)" if status == HOLE else "analysis failed"
    return f"{what}: " + "; ".join(k for k, _ in reasons.most_common(2))


def _reason(note: str) -> str:
    for word in ("triangle inequality", "collinear", "coincide", "positive length"):
        if word in note:
            return word
    return note.split(":")[0][:40]


# --- the stages --------------------------------------------------------------------------------

def run_design_map_batch(design_map: dict, batch: int, batches: int, table: str,
                         sidecar: str) -> dict:
    """The stage ``design_map_batch``: the designs of batch ``batch`` of the grid."""
    m = read_design_map(design_map)
    rows = design_map_rows(m, batch, batches)
    write_table(table, rows, map_columns(m))
    write_sidecar(sidecar, "design_map_batch", {"design_map": m.as_json(), "batch": batch,
                                                "batches": batches},
                  outputs=[table], summary={"designs": len(rows)})
    return {"designs": len(rows)}


def check_same_map(m: DesignMap, paths: list[str]) -> None:
    """Refuse a batch table of the map that another map made (same name, other parameters):
    its sidecar records the map it was made for."""
    from ..core.artifacts import listing_sidecars
    for p in paths:
        for sc, doc, _ in listing_sidecars(p):
            made = doc.get("parameters", {}).get("design_map")
            if made != m.as_json():
                raise ArtifactError(f"input {p} was made for another design map: its sidecar "
                                    f"{sc} records {made!r}, where this job has "
                                    f"{m.as_json()!r}. Delete {Path(p).parent} and rerun the "
                                    "map")


def run_design_map_boundaries(design_map: dict, grid: list[str], batch: int, batches: int,
                              table: str, sidecar: str) -> dict:
    """The stage ``design_map_boundaries``: the boundaries of batch ``batch`` of the edges of
    the grid (every batch of ``design_map_batch``) where the class changes."""
    m = read_design_map(design_map)
    check_same_map(m, grid)
    rows = [r for p in grid for r in read_table(p)]
    bounds = boundary_rows(m, rows, batch, batches)
    write_table(table, bounds, BOUNDARY_COLUMNS)
    write_sidecar(sidecar, "design_map_boundaries", {"design_map": m.as_json(), "batch": batch,
                                                     "batches": batches},
                  inputs=grid, outputs=[table], summary={"boundaries": len(bounds)})
    return {"boundaries": len(bounds)}


def run(design_map: dict, grid: list[str], boundaries: list[str], table: str,
        boundaries_table: str, png: str, svg: str, pdf: str, sidecar: str) -> dict:
    """The stage ``design_map``: ``map.csv`` (every design, in the grid's order),
    ``boundaries.csv``, the figure (PNG, SVG, PDF), and the verdict in the summary of ``map.json``."""
    from ..plot import stem_of
    m = read_design_map(design_map)
    check_same_map(m, [*grid, *boundaries])
    index = ("i", "j")[:len(m.axes)]
    rows = sorted((r for p in grid for r in read_table(p)),
                  key=lambda r: tuple(int(r[c]) for c in index))
    bounds = sorted((r for p in boundaries for r in read_table(p)),
                    key=lambda r: (tuple(int(r[c]) for c in index), r["parameter"]))
    write_table(table, rows, map_columns(m))
    write_table(boundaries_table, bounds, BOUNDARY_COLUMNS)
    drawn = draw(m, rows, bounds, stem_of(png, svg, pdf))
    summary = verdict(m, rows, bounds)
    write_sidecar(sidecar, "design_map", {"design_map": m.as_json()},
                  inputs=[*grid, *boundaries], outputs=[table, boundaries_table, *drawn],
                  summary=summary)
    print(summary["verdict"], flush=True)
    return summary


def design_map_batches(value: object, key: str = "batches") -> int:
    """The jobs a map is split into (each of the two batched stages), checked."""
    return whole_number(value, key, 1, 1024, "jobs")

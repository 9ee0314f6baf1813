"""Joint limits as tables: pure functions that turn answers of
:mod:`rpr3alg.design.joint_limits` (its ``JointLimits``, read by their fields only: this module
imports nothing of the engine) into the rows of ``joint_limits.csv`` and the dict of
``joint_limits.json``. Exact values are written as text (a decimal, or ``p/q``) next to their
floats. Times are left out so that the same config gives byte-identical files (they belong in
the log)."""
from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from ..core.exact import canonical_decimal

NAMES = ("rho1", "rho2", "rho3")        # the joint coordinates, as the columns name them

CSV_COLUMNS = ["entry", "shape",
               *[f"{n}_{e}" for n in NAMES for e in ("min", "max")],
               "r_lo", "r_hi", "modes", "proof",
               *[f"{n}_{e}_exact" for n in NAMES for e in ("min", "max")],
               "r_lo_exact", "r_hi_exact", "optimum", "note"]


def exact_text(x: Fraction) -> str:
    """``x`` as a decimal if it has a finite one, else ``p/q``."""
    try:
        return canonical_decimal(x)
    except ValueError:
        return f"{x.numerator}/{x.denominator}"


def proof_summary(res) -> str:
    """One line: what the answer's proof is (for the CSV's ``proof`` column)."""
    if res.r_lo == 0:
        return "none: " + (res.note or "no free box")
    p = res.proof
    if res.shape == "stroke":
        boxes, parts = p["boxes_evaluated"], (f"{p['cubes']} proved cubes, "
                                              f"{p['witnesses']} witnesses")
    elif res.shape == "box":
        boxes, parts = p["boxes_evaluated"], f"{len(p['runs'])} searches, faces touched"
    else:
        boxes, parts = p["boxes_evaluated"], "witness within r_hi"
    return (f"free by subdivision ({boxes} boxes); {parts}; modes certified at the centre; "
            f"r_hi/r_lo - 1 <= {p.get('tolerance') or p['runs'][0]['tolerance']}")


def csv_rows(results: Sequence[tuple[str, object]]) -> list[dict]:
    """The rows of ``joint_limits.csv``, one per ``(entry, answer)``, keyed by
    :data:`CSV_COLUMNS`."""
    rows = []
    for entry, res in results:
        row: dict = {"entry": entry, "shape": res.shape}
        for n, lo, hi in zip(NAMES, res.lower, res.upper):
            row[f"{n}_min"], row[f"{n}_max"] = float(lo), float(hi)
            row[f"{n}_min_exact"], row[f"{n}_max_exact"] = exact_text(lo), exact_text(hi)
        row.update({"r_lo": float(res.r_lo), "r_hi": float(res.r_hi), "modes": res.modes,
                    "proof": proof_summary(res), "r_lo_exact": exact_text(res.r_lo),
                    "r_hi_exact": exact_text(res.r_hi), "optimum": res.optimum,
                    "note": res.note})
        rows.append({k: row[k] for k in CSV_COLUMNS})
    return rows


def json_dict(results: Sequence[tuple[str, object]], geometry: str) -> dict:
    """The content of ``joint_limits.json``: per entry its box (exact and float), bounds,
    modes, witnesses and proof summary, without times."""
    entries = []
    for entry, res in results:
        d = res.as_dict()
        d.pop("seconds", None)
        d["entry"] = entry
        d["proof_summary"] = proof_summary(res)
        entries.append(d)
    return {"geometry": geometry, "entries": entries}

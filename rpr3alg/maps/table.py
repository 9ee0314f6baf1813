"""Stage ``table``: the certified cusps of a slice as a LaTeX table, in the layout of the
paper's Table 1 (``alpha``, ``theta1``, ``rho2``, ``rho3`` in degrees and length units).

Values are the midpoints of the certified balls of ``cusps.csv`` truncated (not rounded) to
``decimals`` places, as the paper prints them; the caption gives the largest ball radius, so a
reader knows every printed digit is certified.

>>> row = {"cusp": "B", "alpha_deg": "-2.5998", "theta1_deg": "12.3", "rho2": "1.5", "rho3": "2",
...        "radius": "1e-90"}
>>> table_row(row, 2)
'B & -2.59 & 12.30 & 1.50 & 2.00 \\\\\\\\'
"""
from __future__ import annotations

from decimal import ROUND_DOWN, Decimal
from fractions import Fraction

import pandas as pd

from ..core.artifacts import write_atomic, write_sidecar
from ..core.exact import canonical_decimal

COLUMNS = ("alpha_deg", "theta1_deg", "rho2", "rho3")


def truncated(text: str, decimals: int) -> str:
    """``text`` truncated toward zero to ``decimals`` places (the paper's -2.5998 -> -2.59)."""
    return str(Decimal(text).quantize(Decimal(1).scaleb(-decimals), rounding=ROUND_DOWN))


def table_row(row, decimals: int) -> str:
    return " & ".join([str(row["cusp"])] + [truncated(str(row[c]), decimals) for c in COLUMNS]) \
        + r" \\"


def run(cusps: str, rho1: Fraction, tex: str, sidecar: str, decimals: int = 2) -> dict:
    """The stage: ``tex``, a LaTeX ``table`` of the cusps of ``cusps.csv``."""
    frame = pd.read_csv(cusps, dtype=str, keep_default_na=False)
    worst = max((float(r) for r in frame["radius"]), default=0.0)
    lines = [r"\begin{table}[ht]", r"\centering", r"\begin{tabular}{lrrrr}", r"\hline",
             r"cusp & $\alpha$ (deg) & $\theta_1$ (deg) & $\rho_2$ & $\rho_3$ \\", r"\hline"]
    lines += [table_row(r, decimals) for r in frame.to_dict("records")]
    lines += [r"\hline", r"\end{tabular}",
              rf"\caption{{The {len(frame)} certified cusps of the slice $\rho_1 = "
              rf"{canonical_decimal(rho1)}$ (values truncated to {decimals} decimals; largest "
              rf"ball radius {worst:.1e}).}}", r"\end{table}"]
    write_atomic(tex, "\n".join(lines) + "\n")
    write_sidecar(sidecar, "table", {"rho1": canonical_decimal(rho1), "decimals": decimals},
                  inputs=[cusps], outputs=[tex], summary={"cusps": len(frame)})
    return {"cusps": len(frame)}

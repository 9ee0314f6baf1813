"""The LaTeX table of a slice's cusps: the paper's Table 1, digit for digit, at rho1 = 14.98."""
from fractions import Fraction

import pandas as pd

from rpr3alg.core.balls import display, radius
from rpr3alg.maps.table import run
from rpr3alg.steps.cusps import cusp_label

from ..helpers import DATA, stage_outputs


def test_table_prints_the_papers_table_1(tmp_path, paper, analysed):
    cusps = analysed(paper, "14.98").cusps
    rows = [{"cusp": cusp_label(i), "alpha_deg": display(c.alpha_deg),
             "theta1_deg": display(c.theta1_deg), "rho2": display(c.rho2), "rho3": display(c.rho3),
             "radius": f"{max(radius(v) for v in (c.alpha_deg, c.theta1_deg, c.rho2, c.rho3)):.3e}"}
            for i, c in enumerate(cusps)]
    pd.DataFrame(rows).to_csv(tmp_path / "cusps.csv", index=False)
    out = stage_outputs("table", tmp_path)
    assert run(cusps=str(tmp_path / "cusps.csv"), rho1=Fraction("14.98"), **out) == {"cusps": 6}
    body = [line.removesuffix(r" \\").split(" & ")
            for line in open(out["tex"]).read().splitlines() if line[:1].isupper() and "&" in line]
    printed = {tuple(float(x) for x in r[1:]) for r in body}
    # the paper truncates to two decimals (cusp B's alpha = -2.5998... is printed -2.59)
    paper = pd.read_csv(DATA / "paper_table1.csv")
    assert printed == {tuple(r) for r in paper[["alpha_deg", "theta1_deg", "rho2",
                                                "rho3"]].itertuples(index=False)}

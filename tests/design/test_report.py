"""Joint limits as tables: the CSV rows and the JSON dict keep the exact answer (text that parses
back to the same rationals), match their floats, and are the same on a second run."""
from __future__ import annotations

import json
from fractions import Fraction

import pytest

from rpr3alg.core.geometry import Geometry
from rpr3alg.design.joint_limits import singularity_free_cube
from rpr3alg.design.report import CSV_COLUMNS, csv_rows, json_dict

from ..helpers import PAPER


@pytest.fixture(scope="module")
def answers():
    g = Geometry.from_text("paper", PAPER)
    return [("cube at 20", singularity_free_cube(g, ("20", "20", "20"))),
            ("outside", singularity_free_cube(g, ("1", "1", "1")))]


def test_rows_keep_the_exact_answer(answers):
    rows = csv_rows(answers)
    assert [r["entry"] for r in rows] == ["cube at 20", "outside"]
    for row, (_, res) in zip(rows, answers):
        assert list(row) == CSV_COLUMNS
        for k, (lo, hi) in enumerate(zip(res.lower, res.upper)):
            n = f"rho{k + 1}"
            assert Fraction(row[f"{n}_min_exact"]) == lo and Fraction(row[f"{n}_max_exact"]) == hi
            assert row[f"{n}_min"] == float(lo) and row[f"{n}_max"] == float(hi)
        assert Fraction(row["r_lo_exact"]) == res.r_lo and row["r_hi"] == float(res.r_hi)
        assert row["modes"] == res.modes
    assert rows[0]["proof"].startswith("free by subdivision") and rows[0]["modes"] == 4
    assert rows[1]["modes"] == 0 and "outside the workspace" in rows[1]["note"]


def test_json_is_reproducible_and_carries_the_witness(answers):
    d = json_dict(answers, "paper")
    text = json.dumps(d, sort_keys=True)
    assert text == json.dumps(json_dict(answers, "paper"), sort_keys=True)
    assert "seconds" not in text                     # times go to the log
    w = d["entries"][0]["witnesses"][0]
    assert w["kind"] == "singular" and len(w["ends"]) == 2
    assert w["delta_signs"][0] == -w["delta_signs"][1]
    assert Fraction(d["entries"][0]["r_hi"]) == answers[0][1].r_hi

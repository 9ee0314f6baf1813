"""Shared fixtures: the paper's geometries and cached slice analyses."""
from __future__ import annotations

import os
from fractions import Fraction
from pathlib import Path

import pytest

os.environ.setdefault("SYMPY_GROUND_TYPES", "python")

from rpr3alg.core.geometry import Geometry  # noqa: E402
from rpr3alg.steps.pipeline import analyse_slice, derived  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(__file__).resolve().parent / "data"

PAPER = {"A2x": "15.91", "A3x": "0", "A3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84"}
SECOND = {"A2x": "3", "A3x": "1.1", "A3y": "2.7", "d1": "1.3", "d2": "0.9", "d3": "0.4"}

_cache: dict = {}


def scaled_geometry(g: Geometry, s: str) -> Geometry:
    """``g`` with every length multiplied by the decimal ``s`` (e.g. ``"1e-30"``)."""
    from rpr3alg.core.exact import canonical_decimal
    return Geometry.from_text(f"{g.name}_x{s}", {k: canonical_decimal(v * Fraction(s))
                                                 for k, v in g.values().items()})


@pytest.fixture(scope="session")
def paper() -> Geometry:
    return Geometry.from_text("paper", PAPER)


@pytest.fixture(scope="session")
def second() -> Geometry:
    return Geometry.from_text("second", SECOND)


@pytest.fixture(scope="session")
def paper_derived(paper):
    return derived(paper)


@pytest.fixture(scope="session")
def analysed():
    """``analysed(g, "14.98", method)``: a cached :func:`analyse_slice`."""
    def get(g: Geometry, rho1: str, method: str = "paper", digits: int = 90):
        key = (g, rho1, method, digits)
        if key not in _cache:
            _cache[key] = analyse_slice(g, Fraction(rho1), method, digits)
        return _cache[key]
    return get


def workflow_artifacts(w: Path) -> dict[str, bytes]:
    """Every file under ``w/results`` except ``logs/`` and ``benchmarks/`` (they hold timings),
    for byte-for-byte comparisons of workflow runs."""
    out = {}
    for p in sorted((w / "results").rglob("*")):
        rel = p.relative_to(w)
        if p.is_file() and "logs" not in rel.parts and "benchmarks" not in rel.parts:
            out[str(rel)] = p.read_bytes()
    return out

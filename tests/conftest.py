"""Shared fixtures: the paper's geometries, cached slice analyses and traced curves. Found by
pytest for every test folder; the plain constants and functions are in ``helpers.py``."""
from __future__ import annotations

import os
from fractions import Fraction

import pytest

os.environ.setdefault("SYMPY_GROUND_TYPES", "python")

from rpr3alg.core.geometry import Geometry  # noqa: E402
from rpr3alg.steps.pipeline import analyse_slice, derived  # noqa: E402

from .helpers import PAPER, SECOND, TOL  # noqa: E402

_cache: dict = {}
_traced: dict = {}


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


@pytest.fixture(scope="session")
def traced():
    """``traced(g, "14.98")``: the cached curves table of the slice, traced at ``TOL``."""
    def get(g: Geometry, rho1: str):
        key = (g.name, rho1)
        if key not in _traced:
            from rpr3alg.maps.curves import curves_table, trace_singular_curve
            _traced[key] = curves_table(trace_singular_curve(derived(g).F1, g, Fraction(rho1), TOL),
                                        g, Fraction(rho1))
        return _traced[key]
    return get

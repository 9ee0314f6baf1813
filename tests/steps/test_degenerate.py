"""Degenerate and special geometries: a correct result or a clear, specific message."""
from fractions import Fraction

import pytest

from rpr3alg.core.errors import DegenerateError
from rpr3alg.core.geometry import Geometry
from rpr3alg.steps.pipeline import analyse_slice

SIMILAR = {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "2", "d2": "2.5", "d3": "1.5"}
CONGRUENT = {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5", "d3": "3"}
MIRRORED = {"A2x": "4", "A3x": "0", "A3y": "-3", "d1": "2", "d2": "2.5", "d3": "1.5"}


@pytest.mark.parametrize("vals", [SIMILAR, CONGRUENT], ids=["similar", "congruent"])
@pytest.mark.parametrize("method", ["paper", "kernel"])
def test_similar_base_and_platform_is_reported(vals, method):
    g = Geometry.from_text("g", vals)
    with pytest.raises(DegenerateError, match="singular curve splits.*similar base and platform"):
        analyse_slice(g, Fraction(1), method, 40)


def test_mirrored_platform_is_a_generic_manipulator():
    """The same triangle with the opposite orientation is not similar to the base as placed: a
    generic manipulator, whose routes agree."""
    g = Geometry.from_text("g", MIRRORED)
    paper = analyse_slice(g, Fraction(1), "paper", 40)
    kernel = analyse_slice(g, Fraction(1), "kernel", 40)
    assert paper.Q == kernel.Q
    assert len(paper.cusps) == len(kernel.cusps) > 0

from fractions import Fraction

import pytest

from rpr3alg.core.errors import ConfigError, GeometryError
from rpr3alg.core.geometry import Geometry

from ..helpers import PAPER, SECOND


def test_paper_geometry_parameters(paper):
    # beta = atan2(h, p) = 50.5694... degrees (ALGORITHM.md)
    import math
    beta = math.degrees(math.atan2(math.sqrt(paper.h2), paper.p))
    assert abs(beta - 50.5694) < 1e-4
    assert paper.p ** 2 + paper.h2 == paper.d3 ** 2
    assert not paper.is_flat


def test_second_geometry_is_flat(second):
    assert second.is_flat and second.h2 == 0
    assert second.d2 + second.d3 == second.d1


@pytest.mark.parametrize("key,value,message", [
    ("d1", "0", "positive length"), ("d2", "-1", "positive length"),
    ("d3", "40", "triangle inequality"), ("A3y", "0", "collinear"),
    ("A2x", "0", "coincide"), ("d1", "abc", "not a decimal"),
])
def test_bad_geometry_names_key_and_rule(key, value, message):
    vals = dict(PAPER, **{key: value})
    with pytest.raises(ConfigError, match=f"geometries.paper.{key}.*{message}"):
        Geometry.from_text("paper", vals)


def test_missing_and_unknown_parameters():
    with pytest.raises(GeometryError, match="lacks the parameter"):
        Geometry.from_text("g", {k: v for k, v in PAPER.items() if k != "d3"})
    with pytest.raises(GeometryError, match="geometries.g.rho_1.*not a geometry parameter"):
        Geometry.from_text("g", dict(PAPER, rho_1="3"))


def test_exact_rationals_from_text():
    g = Geometry.from_text("s", SECOND)
    assert g.A3x == Fraction(11, 10) and g.d3 == Fraction(2, 5)


def test_direct_construction_is_checked_like_the_config():
    """``Geometry(...)`` built directly (not through the config) is checked with the config's
    messages; decimal text and Fractions are exact, binary floats refused."""
    g = Geometry("paper", A2x="15.91", A3x=0, A3y=10, d1=Fraction("17.04"), d2="16.54", d3="20.84")
    assert g == Geometry.from_text("paper", PAPER) and g.A2x == Fraction(1591, 100)
    for over, key, rule in (({"d1": -1}, "d1", "positive length"),
                            ({"d1": "40"}, "d1", "triangle inequality"),
                            ({"A3y": 0}, "A3y", "collinear"),
                            ({"A2x": 15.91}, "A2x", "binary float"),
                            ({"d2": "abc"}, "d2", "not a decimal")):
        vals = dict(PAPER, **over)
        with pytest.raises(ConfigError) as err:
            Geometry("paper", **vals)
        assert err.value.key == f"geometries.paper.{key}" and rule in str(err.value)


def test_congruent_and_mirror_congruent_designs_are_told_apart():
    """Directly congruent at 0 or 180 degrees, mirror-congruent, similar, generic: each once."""
    from rpr3alg.core.geometry import congruent_turn, mirror_congruent
    tri = {"d1": "10.5", "d2": "8.5", "d3": "5"}
    cases = {("10.5", "3", "4"): (0, False), ("-10.5", "-3", "-4"): (180, False),
             ("10.5", "3", "-4"): (None, True), ("-10.5", "-3", "4"): (None, True),
             ("21", "6", "8"): (None, False), ("10.5", "3", "4.5"): (None, False)}
    for (x2, x3, y3), (turn, mirror) in cases.items():
        g = Geometry.from_text("g", {"A2x": x2, "A3x": x3, "A3y": y3, **tri})
        assert (congruent_turn(g), mirror_congruent(g)) == (turn, mirror), (x2, x3, y3)

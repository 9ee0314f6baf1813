"""The library's entry point ``analyse_slice``: exact arguments, checked as the config checks
them, and the same cusps as the workflow's stages."""
from fractions import Fraction

import pytest

from rpr3alg.core.errors import ConfigError
from rpr3alg.steps.pipeline import analyse_slice


def test_decimal_text_and_fraction_give_the_same_slice(paper, analysed):
    a = analyse_slice(paper, "14.98", method="kernel", digits=40)
    b = analysed(paper, "14.98", "kernel", 40)
    assert [c.theta1_deg.mid() for c in a.cusps] == [c.theta1_deg.mid() for c in b.cusps]
    assert len(a.cusps) == 6


@pytest.mark.parametrize("args,key,rule", [
    ((14.98,), "rho1", "not as a binary float"),   # 4216495151125627/281474976710656, not 749/50
    (("-3",), "rho1", "positive leg length"),
    ((Fraction(0),), "rho1", "positive leg length"),
    (("14.98", "kernal"), "route", "one of paper, kernel"),
    (("14.98", "kernel", 5), "precision_digits", "out of range"),
    (("14.98", "kernel", True), "precision_digits", "boolean"),
])
def test_arguments_are_checked_with_the_config_messages(paper, args, key, rule):
    with pytest.raises(ConfigError) as err:
        analyse_slice(paper, *args)
    assert err.value.key == key and rule in str(err.value)


def test_a_geometry_is_required():
    with pytest.raises(ConfigError, match="must be a rpr3alg.core.geometry.Geometry"):
        analyse_slice({"A2x": "15.91"}, "14.98")

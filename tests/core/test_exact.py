from fractions import Fraction

import pytest

from rpr3alg.core.errors import ConfigError
from rpr3alg.core.exact import canonical_decimal, fraction_text, parse_decimal


@pytest.mark.parametrize("text,value", [("14.98", Fraction(749, 50)), ("17", Fraction(17)),
                                        ("17.00", Fraction(17)), ("0.05", Fraction(1, 20)),
                                        ("1.5e1", Fraction(15)), ("-2.5", Fraction(-5, 2)),
                                        (" 3 ", Fraction(3))])
def test_decimal_text_is_exact(text, value):
    assert parse_decimal(text, "k") == value


@pytest.mark.parametrize("bad", ["abc", "1/3", "nan", ".inf", "", "1.2.3", "0x10"])
def test_non_decimal_text_names_the_key(bad):
    with pytest.raises(ConfigError, match="slices\\[0\\].rho1"):
        parse_decimal(bad, "slices[0].rho1")


def test_binary_float_is_refused():
    with pytest.raises(ConfigError, match="binary float"):
        parse_decimal(14.98, "rho1")


@pytest.mark.parametrize("x,text", [(Fraction(17), "17"), (Fraction(749, 50), "14.98"),
                                    (Fraction(1, 20), "0.05"), (Fraction(1, 8), "0.125"),
                                    (Fraction(-3, 2), "-1.5"), (Fraction(1000), "1000")])
def test_canonical_decimal_round_trips(x, text):
    assert canonical_decimal(x) == text
    assert parse_decimal(text, "k") == x


def test_canonical_decimal_refuses_non_terminating():
    with pytest.raises(ValueError):
        canonical_decimal(Fraction(1, 3))


def test_fraction_text():
    assert fraction_text(Fraction(-7, 3)) == "-7/3"
    assert fraction_text(Fraction(4)) == "4"

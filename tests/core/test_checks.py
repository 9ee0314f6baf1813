"""The argument checks the config and the library share: each gives the exact value it
promises for good input, and refuses bad input with a ConfigError whose key is the one given
(or the documented default) and whose message says why in the words a user acts on."""
from decimal import Decimal
from fractions import Fraction

import pytest

from rpr3alg.core.checks import (MAX_NAME_LENGTH, MAX_RHO1_TEXT, MAX_SWEEP_SLICES,
                                 PRECISION_RANGE, Limits, decimal_value, digits_setting,
                                 geometry_argument, geometry_name, joint_point, leg_length,
                                 rho1_interval, route_setting, slice_rho1, stroke_limits,
                                 whole_number)
from rpr3alg.core.errors import ConfigError
from rpr3alg.core.geometry import Geometry

from ..helpers import PAPER


def refused(call, key: str, *words: str) -> ConfigError:
    """``call()`` raises a ConfigError for ``key`` whose message holds every one of ``words``."""
    with pytest.raises(ConfigError) as err:
        call()
    assert err.value.key == key, str(err.value)
    assert f"config key '{key}'" in str(err.value)
    for w in words:
        assert w in str(err.value), (w, str(err.value))
    return err.value


# --- whole numbers ------------------------------------------------------------------------------------

@pytest.mark.parametrize("value,n", [("90", 90), (90, 90), (" 90 ", 90), ("+50", 50),
                                     ("20", 20), (2000, 2000)])
def test_whole_number_reads_whole_numbers_in_range(value, n):
    assert whole_number(value, "k", 20, 2000) == n


@pytest.mark.parametrize("value,n", [("1e2", 100), ("100.0", 100), (100.0, 100), ("1.5E2", 150)])
def test_whole_number_float_literal_says_the_number_to_write(value, n):
    refused(lambda: whole_number(value, "precision_digits", 20, 2000, "decimal digits"),
            "precision_digits", "float literal", f"write {n}", "decimal digits", "[20, 2000]")


def test_whole_number_float_literal_out_of_range_says_so():
    refused(lambda: whole_number("1e5", "k", 20, 2000), "k", "float literal", "100000",
            "out of range")


@pytest.mark.parametrize("value", ["1.5", "abc", "", "-5", "1/2", "٣", "²", "1_000", "nan",
                                   float("inf")])
def test_whole_number_refuses_what_is_not_one(value):
    refused(lambda: whole_number(value, "jobs", 1, 64, "jobs"), "jobs",
            "a whole number of jobs in [1, 64]")


@pytest.mark.parametrize("value", ["19", 2001, "100000"])
def test_whole_number_out_of_range_gives_the_range(value):
    refused(lambda: whole_number(value, "k", 20, 2000), "k", "out of range", "[20, 2000]")


@pytest.mark.parametrize("value", [True, False])
def test_whole_number_refuses_booleans(value):
    # bool is an int in Python: True would pass as 1
    refused(lambda: whole_number(value, "k", 0, 10), "k", "boolean")


# --- digits, routes ---------------------------------------------------------------------------------

def test_digits_setting_bounds_are_inclusive():
    lo, hi = PRECISION_RANGE
    assert digits_setting(str(lo)) == lo and digits_setting(hi) == hi
    refused(lambda: digits_setting(lo - 1), "precision_digits", "out of range", "decimal digits")
    refused(lambda: digits_setting(hi + 1), "precision_digits", "out of range")


def test_digits_setting_names_the_key_given():
    refused(lambda: digits_setting("1e2", "sweeps[0].digits"), "sweeps[0].digits",
            "float literal", "write 100")


@pytest.mark.parametrize("route", ["paper", "kernel"])
def test_route_setting_accepts_the_routes(route):
    assert route_setting(route) == route


@pytest.mark.parametrize("bad", ["Paper", "method", "", None, ["paper"]])
def test_route_setting_refuses_other_values(bad):
    refused(lambda: route_setting(bad), "route", "must be one of paper, kernel")


# --- leg lengths and rho1 -----------------------------------------------------------------------------

@pytest.mark.parametrize("value,x", [("14.98", Fraction(749, 50)), (17, Fraction(17)),
                                     (Decimal("0.05"), Fraction(1, 20)),
                                     (Fraction(1, 3), Fraction(1, 3)), ("1e-30", Fraction(1, 10 ** 30))])
def test_leg_length_is_exact(value, x):
    assert leg_length(value) == x


def test_leg_length_refuses_a_binary_float_saying_what_to_write():
    refused(lambda: leg_length(14.98), "rho1", "binary float", "4216495151125627/281474976710656",
            "'14.98'")


@pytest.mark.parametrize("value", ["0", "-2", Fraction(-1, 2)])
def test_leg_length_must_be_positive(value):
    refused(lambda: leg_length(value, "rho2"), "rho2", "positive leg length")


def test_leg_length_zero_when_allowed():
    assert leg_length("0", allow_zero=True) == 0
    refused(lambda: leg_length("-1", allow_zero=True), "rho1", "positive leg length")


@pytest.mark.parametrize("value,words", [(True, "boolean"), ([1], "not a number"),
                                         ("abc", "not a decimal")])
def test_leg_length_refuses_non_numbers(value, words):
    refused(lambda: leg_length(value, "connect.rho3"), "connect.rho3", words)


def test_slice_rho1_is_the_exact_decimal():
    assert slice_rho1("14.98") == Fraction(749, 50)
    assert slice_rho1("17.00") == 17
    assert slice_rho1("1e-60") == Fraction(1, 10 ** 60)     # short in its scientific form


def test_slice_rho1_refuses_a_rational_without_decimal_expansion():
    err = refused(lambda: slice_rho1(Fraction(1, 3), "slices[1].rho1"), "slices[1].rho1",
                  "no finite decimal expansion", "give a decimal")
    assert "'1/3'" in str(err) and "Fraction(" not in str(err)


@pytest.mark.parametrize("value", ["0", "-3"])
def test_slice_rho1_must_be_positive(value):
    refused(lambda: slice_rho1(value), "rho1", "positive leg length")


def test_slice_rho1_folder_name_length():
    ok = "1." + "1234567" * ((MAX_RHO1_TEXT - 2) // 7) + "1" * ((MAX_RHO1_TEXT - 2) % 7)
    assert len(ok) == MAX_RHO1_TEXT and slice_rho1(ok) == Fraction(ok)
    long = ok + "3"
    refused(lambda: slice_rho1(long), "rho1", f"{len(long)} characters", "rho1_",
            f"at most {MAX_RHO1_TEXT}")


def test_decimal_value_shows_a_fraction_as_text():
    assert decimal_value("0.125", "k") == Fraction(1, 8)
    err = refused(lambda: decimal_value(Fraction(2, 7), "k"), "k", "no finite decimal expansion")
    assert "'2/7'" in str(err)


# --- ranges of rho1 -----------------------------------------------------------------------------------

def test_rho1_interval_values():
    assert rho1_interval("1", "2", "0.1") == (1, 2, Fraction(1, 10))
    assert rho1_interval("0.05", "50") == (Fraction(1, 20), 50)


def test_rho1_interval_refuses_a_reversed_range_naming_the_other_end():
    refused(lambda: rho1_interval("50", "0.05", keys=("start", "stop", "step")), "start",
            "must be below stop (0.05)")


def test_rho1_interval_single_value_is_not_a_range():
    keys = ("sweeps[0].rho1.from", "sweeps[0].rho1.to", "sweeps[0].rho1.step")
    refused(lambda: rho1_interval("2", "2.0", "0.1", keys=keys), keys[0],
            "must be below to (2)", "single slice", "analyse it as a slice")


@pytest.mark.parametrize("step", ["0", "-0.1"])
def test_rho1_interval_step_must_be_positive(step):
    refused(lambda: rho1_interval("1", "2", step), "step", "must be positive")


@pytest.mark.parametrize("start", ["0", "-1"])
def test_rho1_interval_start_must_be_positive(start):
    refused(lambda: rho1_interval(start, "2"), "from", "positive leg length")


def test_rho1_interval_slice_cap_is_exact():
    # (1.999999 - 1) / 0.000001 + 1 = 10^6 slices: the cap; one more step is refused
    assert rho1_interval("1", "1.999999", "0.000001")[2] == Fraction(1, 10 ** 6)
    refused(lambda: rho1_interval("1", "2", "0.000001"), "step",
            f"gives {MAX_SWEEP_SLICES + 1} slices", f"at most {MAX_SWEEP_SLICES}")


def test_rho1_interval_refuses_non_decimals_naming_the_key():
    refused(lambda: rho1_interval("1", "abc", keys=("a.from", "a.to", "a.step")), "a.to",
            "not a decimal")
    refused(lambda: rho1_interval("1", "2", Fraction(1, 3)), "step", "no finite decimal expansion")


# --- geometry names and arguments -----------------------------------------------------------------

LONGEST = "abcdefghijklmnopqrstuvwxyz0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ-_"   # 64, not periodic


@pytest.mark.parametrize("name", ["paper", "g-1_x", "A", "123", LONGEST])
def test_geometry_name_accepts_names_of_letters_digits_dash_underscore(name):
    assert geometry_name(name) == name


@pytest.mark.parametrize("name", ["../../escape", "a/b", "a b", "rho1.5", "", "é", "a\n", None, 5])
def test_geometry_name_refuses_what_is_not_a_folder_name(name):
    refused(lambda: geometry_name(name), f"geometries.{name}", "letters (ASCII), digits, '-' and '_'",
            "used in paths")


def test_geometry_name_names_the_key_given():
    refused(lambda: geometry_name("../../escape", "name"), "name", "used in paths")


def test_geometry_name_reserved_and_option_like():
    refused(lambda: geometry_name("studies"), "geometries.studies", "reserved", "another name")
    refused(lambda: geometry_name("-x"), "geometries.-x", "must not start with '-'")


def test_geometry_name_length_cap():
    assert len(LONGEST) == MAX_NAME_LENGTH
    name = LONGEST + "c"
    assert len(name) == MAX_NAME_LENGTH + 1
    err = refused(lambda: geometry_name(name), f"geometries.{name[:20]}...({len(name)} characters)",
                  f"{len(name)} characters long", f"at most {MAX_NAME_LENGTH}")
    assert name not in str(err)                     # a long name is shown shortened


@pytest.mark.parametrize("name", ["x" * 20, "ab" * 20, "g-" + "7" * 20])
def test_geometry_name_refuses_periodic_endings(name):
    refused(lambda: geometry_name(name), f"geometries.{name}", "repeated 20 times", "Snakemake")


def test_geometry_name_just_below_the_period_is_accepted():
    assert geometry_name("x" * 19) == "x" * 19 and geometry_name("g-" + "ab" * 19)


def test_geometry_argument():
    g = Geometry.from_text("paper", PAPER)
    assert geometry_argument(g) is g
    refused(lambda: geometry_argument(dict(PAPER)), "geometry", "Geometry.from_text")


# --- strokes and joint points -----------------------------------------------------------------------

def test_stroke_limits_values():
    lim = stroke_limits(["10", "30"])
    assert (lim.lo, lim.hi) == (10, 30) and lim.text() == "10..30"
    assert stroke_limits(("0", "5.5")) == Limits(Fraction(0), Fraction(11, 2))
    assert stroke_limits(None) is None and stroke_limits(lim) is lim


def test_limits_contains_is_strict():
    lim = Limits(Fraction(10), Fraction(30))
    assert lim.contains(Fraction(20)) and lim.contains(Fraction(1001, 100))
    assert not lim.contains(Fraction(10)) and not lim.contains(Fraction(30))
    assert not lim.contains(Fraction(5)) and not lim.contains(Fraction(31))


@pytest.mark.parametrize("value,words", [(["30", "10"], "0 <= rho_min < rho_max"),
                                         (["10", "10"], "0 <= rho_min < rho_max"),
                                         (["-1", "5"], "0 <= rho_min < rho_max"),
                                         (["10"], "two leg lengths"), ("10..30", "two leg lengths"),
                                         (["1", "2", "3"], "two leg lengths")])
def test_stroke_limits_refusals(value, words):
    refused(lambda: stroke_limits(value, "connect[0].limits"), "connect[0].limits", words)


def test_stroke_limits_names_the_end_point_that_is_not_a_decimal():
    refused(lambda: stroke_limits(["10", "x"]), "limits[1]", "not a decimal")
    refused(lambda: stroke_limits([10.5, "30"]), "limits[0]", "binary float")


LIMITS = Limits(Fraction(10), Fraction(30))


def test_joint_point_is_exact_inside_the_strokes():
    assert joint_point("14.98", "20", "29.99", LIMITS) == (Fraction(749, 50), 20,
                                                           Fraction(2999, 100))
    assert joint_point("5", "50", "0.5", None) == (5, 50, Fraction(1, 2))
    assert joint_point("20", "20", "20", LIMITS, "joint", key="connect[1]") == (20, 20, 20)


@pytest.mark.parametrize("leg,value", [("rho1", "10"), ("rho2", "30"), ("rho3", "31"),
                                       ("rho1", "9.99")])
def test_joint_point_outside_or_on_the_strokes_is_refused(leg, value):
    rho = {"rho1": "20", "rho2": "20", "rho3": "20", leg: value}
    refused(lambda: joint_point(rho["rho1"], rho["rho2"], rho["rho3"], LIMITS, key="connect[2]"),
            f"connect[2].{leg}", "strictly inside the strokes [10..30]")


def test_joint_point_legs_must_be_positive():
    refused(lambda: joint_point("20", "-1", "20", None), "connect.rho2", "positive leg length")


def test_joint_point_motion():
    refused(lambda: joint_point("20", "20", "20", LIMITS, "walk"), "connect.motion",
            "must be one of slice, joint")
    refused(lambda: joint_point("20", "20", "20", None, "joint"), "connect.limits",
            "must be given", "rho_min > 0", "motion: joint")
    refused(lambda: joint_point("20", "20", "20", Limits(Fraction(0), Fraction(30)), "joint"),
            "connect.limits", "rho_min > 0")

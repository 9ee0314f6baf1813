"""The config contract: every key read by its kind, exact decimal text, canonical rho1, errors
naming keys."""
from fractions import Fraction

import pytest

from rpr3alg.workflow.config import settings
from rpr3alg.workflow.loader import load_config, load_text_yaml
from rpr3alg.core.errors import ConfigError

from ..helpers import PAPER, ROOT


def _cfg(**kw):
    base = {"geometries": {"paper": dict(PAPER)}, "slices": [{"geometry": "paper", "rho1": "14.98"}]}
    base.update(kw)
    return base


def test_default_config_reads_exact_text():
    cfg = load_text_yaml(ROOT / "config" / "config.yaml")
    assert cfg["geometries"]["paper"]["A2x"] == "15.91"   # text, not a float
    st = settings(cfg)
    assert st.geometries["paper"].A2x == Fraction(1591, 100)
    assert [s.rho1_text for s in st.slices] == ["14.98", "17"]
    assert st.precision_digits == 90 and st.route == "paper"


def test_equal_rho1_values_are_one_slice(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("geometries:\n  paper: {A2x: 15.91, A3x: 0, A3y: 10, d1: 17.04, d2: 16.54, d3: 20.84}\n"
                 "slices:\n  - {geometry: paper, rho1: 17}\n  - {geometry: paper, rho1: 17.0}\n"
                 "  - {geometry: paper, rho1: '17.00'}\n  - {geometry: paper, rho1: 0.050}\n")
    st = settings(load_config([p]))
    assert [s.rho1_text for s in st.slices] == ["17", "0.05"]


def test_many_digit_decimal_is_not_rounded(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("geometries:\n  g: {A2x: 15.910000000000000000001, A3x: 0, A3y: 10, d1: 17.04,"
                 " d2: 16.54, d3: 20.84}\nslices: []\n")
    st = settings(load_config([p]))
    assert st.geometries["g"].A2x == Fraction("15.910000000000000000001")


@pytest.mark.parametrize("cfg,key,rule", [
    (_cfg(rho_1=3), "rho_1", "not a config key"),
    (_cfg(slices=[{"geometry": "nope", "rho1": "3"}]), "slices[0].geometry", "names no geometry"),
    (_cfg(slices=[{"geometry": "paper", "rho1": "0"}]), "slices[0].rho1", "positive"),
    (_cfg(slices=[{"geometry": "paper", "rho1": "-2"}]), "slices[0].rho1", "positive"),
    (_cfg(slices=[{"geometry": "paper", "rho1": "x"}]), "slices[0].rho1", "not a decimal"),
    (_cfg(slices=[{"geometry": "paper", "rho_1": "3"}]), "slices[0].rho_1", "not a slice key"),
    (_cfg(slices=[{"geometry": "paper"}]), "slices[0]", "needs both"),
    (_cfg(precision_digits="5"), "precision_digits", "out of range"),
    (_cfg(precision_digits="ninety"), "precision_digits", "whole number"),
    (_cfg(method="fast"), "method", "one of paper, kernel"),
    (_cfg(geometries={}), "geometries", "must map"),
    (_cfg(geometries={"a/b": dict(PAPER)}), "geometries.a/b", "name of letters"),
    (_cfg(geometries={"paper": dict(PAPER, d1="nan")}), "geometries.paper.d1", "not a decimal"),
    (_cfg(geometries={"paper": dict(PAPER, d1=".inf")}), "geometries.paper.d1", "not a decimal"),
    (_cfg(sweeps=[{"geometry": "paper", "rho1": {"from": "1", "to": "2", "step": "0"}}]),
     "sweeps[0].rho1.step", "positive"),
    (_cfg(sweeps=[{"geometry": "paper", "rho1": {"from": "3", "to": "2", "step": "1"}}]),
     "sweeps[0].rho1.from", "must be below to (2)"),
    # a sweep of one value passed the checks, then failed 23 s later in its critical job
    (_cfg(sweeps=[{"geometry": "paper", "rho1": {"from": "2", "to": "2.0", "step": "1"}}]),
     "sweeps[0].rho1.from", "must be below to (2): from = to is a single slice"),
    (_cfg(completeness=[{"geometry": "paper", "from": "2", "to": "2"}]),
     "completeness[0].from", "must be below to (2)"),
    (_cfg(sweeps=[{"geometry": "x", "rho1": {"from": "1", "to": "2", "step": "1"}}]),
     "sweeps[0].geometry", "names no geometry"),
    (_cfg(sweeps=[{"geometry": "paper", "rho1": {"from": "1", "to": "2"}}]),
     "sweeps[0].rho1", "must be {from"),
    (_cfg(curves={"tol": "1"}), "curves.tol", "not a key of curves"),
    (_cfg(modes={"box": ["0", "50", "10", "5"]}), "modes.box", "min < max"),
])
def test_bad_config_names_the_key(cfg, key, rule):
    with pytest.raises(ConfigError) as err:
        settings(cfg)
    assert err.value.key == key
    assert rule in str(err.value)


def test_sweep_values_are_exact():
    from rpr3alg.sweeps.sweep import sweep_values
    vals = sweep_values(Fraction("0.05"), Fraction(50), Fraction("0.05"))
    assert len(vals) == 1000 and vals[-1] == 50 and vals[1] == Fraction(1, 10)


# --- files named with their line, paths Snakemake accepts, messages that say what ---

from rpr3alg.core.checks import leg_length  # noqa: E402
from rpr3alg.workflow.config import MAX_SLICES, check_config_files  # noqa: E402
from rpr3alg.core.exact import canonical_decimal, is_periodic_text, parse_decimal  # noqa: E402


@pytest.mark.parametrize("value,rule", [
    (True, "is a boolean: give a whole number of decimal digits"),
    ("3.5", "must be a whole number of decimal digits"),
])
def test_whole_numbers_say_what_they_count(value, rule):
    with pytest.raises(ConfigError, match=rule):
        settings(_cfg(precision_digits=value))


@pytest.mark.parametrize("suffix,text", [(".json", '{"precision_digits": 1e2}'),
                                         (".yaml", "precision_digits: 1e2\n"),
                                         (".yaml", "precision_digits: 100.0\n")])
def test_a_float_literal_for_a_whole_number_says_what_to_write(tmp_path, suffix, text):
    """``precision_digits: 1e2`` was told "must be a whole number ... in [20, 2000]",
    though 100 is one."""
    p = tmp_path / f"c{suffix}"
    p.write_text(text)
    with pytest.raises(ConfigError) as err:
        settings(load_config([ROOT / "config" / "config.yaml", p]))
    assert err.value.key == "precision_digits"
    assert "is a float literal" in str(err.value) and "write 100," in str(err.value)
    with pytest.raises(ConfigError, match="float literal .* that is 100000, out of range"):
        settings(_cfg(precision_digits="1e5"))


def test_resolution_is_pixels_and_booleans_are_not_floats():
    with pytest.raises(ConfigError, match="whole number of pixels per side in"):
        settings(_cfg(modes={"resolution": "3.5"}))
    geo = dict(PAPER, d1=True)
    with pytest.raises(ConfigError, match="'geometries.paper.d1' = True is a boolean, not a number"):
        settings(_cfg(geometries={"paper": geo}))


@pytest.mark.parametrize("name,rule", [
    ("a" * 300, "is 300 characters long: give at most 64"),
    ("paper" + "x" * 20, "repeated 20 times or more"),
    ("pap/er", r"letters \(ASCII\), digits"),
    ("-paper", "must not start with '-'"),
])
def test_geometry_names_fit_a_path(name, rule):
    with pytest.raises(ConfigError, match=rule):
        settings(_cfg(geometries={name: dict(PAPER)}, slices=[]))


@pytest.mark.parametrize("text", ["14.33333333333333333333", "1e20", "1.7e-29", "0.05", "17",
                                  "123456789.123456789123456789", "5e-300"])
def test_rho1_path_text_reads_back_and_is_not_periodic(text):
    x = parse_decimal(text, "rho1")
    path = canonical_decimal(x)
    assert parse_decimal(path, "rho1") == x and not is_periodic_text(path)
    import re
    constraint = re.search(r'rho1=r"([^"]+)"', (ROOT / "rules" / "common.smk").read_text()).group(1)
    assert re.fullmatch(constraint, path), path


def test_rho1_too_long_for_a_folder_name_is_refused():
    with pytest.raises(ConfigError, match="round it to at most 64"):
        settings(_cfg(slices=[{"geometry": "paper", "rho1": "1." + "12345678" * 10}]))


def test_many_slices_are_deduplicated_in_order_and_capped():
    many = [{"geometry": "paper", "rho1": f"{k % 997 + 1}.25"} for k in range(MAX_SLICES)]
    st = settings(_cfg(slices=many))
    assert len(st.slices) == 997 and st.slices[0].rho1 == Fraction(5, 4)
    assert [s.rho1 for s in st.slices] == [Fraction(4 * k + 5, 4) for k in range(997)]
    with pytest.raises(ConfigError, match=f"lists more than {MAX_SLICES} slices.*use sweeps"):
        settings(_cfg(slices=many + many[:1]))


def test_exact_numbers_of_every_python_type_are_one_value():
    """``Decimal("14.98")`` and ``np.int64(17)`` were "not a number"; the one parser
    of exact numbers (``parse_decimal``) takes every exact type, for the config and the API."""
    from decimal import Decimal
    import numpy as np
    for value, exact in ((Decimal("14.98"), Fraction(749, 50)), (Decimal("1.7E+1"), Fraction(17)),
                         (np.int64(17), Fraction(17)), (np.uint8(17), Fraction(17)),
                         (Fraction(749, 50), Fraction(749, 50)), ("14.98", Fraction(749, 50))):
        assert parse_decimal(value, "rho1") == exact and leg_length(value) == exact
        st = settings(_cfg(slices=[{"geometry": "paper", "rho1": value}]))
        assert st.slices[0].rho1 == exact
    for bad, rule in ((np.float64(14.98), "exactly 4216495151125627/281474976710656"),
                      (np.float32(17), "binary float"), (Decimal("NaN"), "not a decimal"),
                      (np.bool_(True), "boolean"), (Decimal("1e5000"), "exponent beyond")):
        with pytest.raises(ConfigError, match=rule) as err:
            settings(_cfg(slices=[{"geometry": "paper", "rho1": bad}]))
        assert err.value.key == "slices[0].rho1"


def test_leg_length_refuses_floats_and_non_positive_values():
    assert leg_length("14.98") == Fraction(749, 50) and leg_length(Fraction(3, 2)) == Fraction(3, 2)
    for bad, rule in ((14.98, "binary float"), ("0", "positive"), (-1, "positive"),
                      (True, "boolean"), (None, "not a number")):
        with pytest.raises(ConfigError, match=rule):
            leg_length(bad)


def test_check_config_names_the_file(tmp_path):
    p = tmp_path / "study.yaml"
    p.write_text("slices:\n  - {geometry: paper, rho1: 14.98}\n  - {geometry: papr, rho1: 3}\n")
    with pytest.raises(ConfigError, match=r"slices\[1\].geometry"):
        check_config_files([p], ROOT / "config" / "config.yaml", tmp_path / "results")
    import subprocess
    import sys
    q = subprocess.run([sys.executable, "-m", "rpr3alg", "check-config", str(tmp_path / "no.yaml")],
                       cwd=ROOT, capture_output=True, text=True)
    assert q.returncode == 2 and "no.yaml': does not exist" in q.stderr and "Traceback" not in q.stderr



def test_completeness_entries_are_exact_and_checked():
    st = settings(_cfg(completeness=[{"geometry": "paper", "from": "0.05", "to": "50"}]))
    (c,) = st.completeness
    assert (c.geometry, c.start, c.stop, c.digits) == ("paper", Fraction(1, 20), Fraction(50), 30)
    bad = [({"geometry": "paper", "from": "5", "to": "1"}, "completeness[0].from", "below to"),
           ({"geometry": "paper", "from": "0", "to": "1"}, "completeness[0].from", "positive"),
           ({"geometry": "nope", "from": "1", "to": "2"}, "completeness[0].geometry", "names no"),
           ({"geometry": "paper", "from": "1"}, "completeness[0]", "needs"),
           ({"geometry": "paper", "from": "1", "to": "2", "step": "1"}, "completeness[0]", "step")]
    for entry, key, words in bad:
        with pytest.raises(ConfigError) as err:
            settings(_cfg(completeness=[entry]))
        assert key in str(err.value) and words in str(err.value), str(err.value)


def test_a_geometry_with_a_sweep_takes_its_range_from_the_sweep():
    sweep = {"geometry": "paper", "rho1": {"from": "1", "to": "2", "step": "0.5"}}
    with pytest.raises(ConfigError) as err:
        settings(_cfg(sweeps=[sweep], completeness=[{"geometry": "paper", "from": "1", "to": "3"}]))
    assert "completeness[0].geometry" in str(err.value) and "has a sweep" in str(err.value)


def test_job_server_is_a_boolean_also_as_command_line_text():
    assert settings(_cfg()).job_server is True            # on by default
    assert settings(_cfg(job_server=False)).job_server is False
    # snakemake --config job_server=true passes the text 'true' (only True/False become bools)
    assert settings(load_config([], {"geometries": {"paper": dict(PAPER)},
                                     "job_server": "false"})).job_server is False
    for bad in ("yes", "1", 1, None):
        with pytest.raises(ConfigError, match="job_server.*must be true or false"):
            settings(_cfg(job_server=bad))


def test_joint_limits_entries_are_exact_and_checked():
    st = settings(_cfg(joint_limits=[
        {"geometry": "paper", "rho1": "20", "rho2": 20, "rho3": "20.0"},
        {"geometry": "paper", "rho1": 20, "rho2": 20, "rho3": 21, "shape": "box",
         "tolerance": "1e-9"},
        {"geometry": "paper", "stroke": "common", "from": 0, "to": "60"}]))
    cube, box, stroke = st.joint_limits
    assert cube.shape == "cube" and cube.point == (20, 20, 20)
    assert cube.tolerance == Fraction(1, 10**6) and box.tolerance == Fraction(1, 10**9)
    assert (stroke.shape, stroke.point, stroke.start, stroke.stop) == ("common", None, 0, 60)
    assert stroke.as_json() == {"shape": "common", "point": None, "from": "0", "to": "60",
                                "tolerance": "0.000001"}


@pytest.mark.parametrize("entry, key, rule", [
    ({"rho1": 20, "rho2": 20}, "joint_limits[0]", "needs rho1, rho2 and rho3"),
    ({"rho1": 20, "rho2": 0, "rho3": 20}, "joint_limits[0].rho2", "positive leg length"),
    ({"rho1": 20, "rho2": 20, "rho3": 20, "shape": "ball"}, "joint_limits[0].shape",
     "one of cube, box"),
    ({"stroke": "common", "rho1": 20}, "joint_limits[0]", "takes no point and no shape"),
    ({"stroke": "common", "from": 30, "to": 20}, "joint_limits[0].to", "above the stroke's"),
    ({"stroke": "all"}, "joint_limits[0].stroke", "must be one of"),
    ({"rho1": 20, "rho2": 20, "rho3": 20, "to": 30}, "joint_limits[0].to", "common stroke only"),
    ({"rho1": 20, "rho2": 20, "rho3": 20, "tolerance": "0.5"}, "joint_limits[0].tolerance",
     "[1e-12, 0.1]"),
    ({"rho1": 20, "rho2": 20, "rho3": 20, "tolerance": "-1"}, "joint_limits[0].tolerance",
     "positive"),
    ({"rho1": 20, "rho2": 20, "rho3": 20, "size": 3}, "joint_limits[0].size", "not a"),
])
def test_bad_joint_limits_entries_name_the_key(entry, key, rule):
    with pytest.raises(ConfigError) as err:
        settings(_cfg(joint_limits=[{"geometry": "paper", **entry}]))
    assert err.value.key == key and rule in str(err.value), str(err.value)


def test_a_repeated_joint_limits_entry_is_refused():
    e = {"geometry": "paper", "rho1": 20, "rho2": 20, "rho3": 20}
    with pytest.raises(ConfigError, match="repeats joint_limits\\[0\\]"):
        settings(_cfg(joint_limits=[e, {**e, "rho1": "20.0"}]))

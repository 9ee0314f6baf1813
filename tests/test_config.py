"""The config contract: decimal text, canonical rho1, merge order, errors naming keys."""
from fractions import Fraction

import pytest

from rpr3alg.config import load_config, load_text_yaml, merge, settings
from rpr3alg.errors import ConfigError

from .conftest import PAPER, ROOT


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
    assert st.precision_digits == 90 and st.method == "paper"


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


def test_merge_replaces_lists_and_merges_mappings():
    a = {"geometries": {"x": {"A2x": "1"}}, "slices": [1, 2]}
    b = {"geometries": {"y": {"A2x": "2"}}, "slices": [3]}
    m = merge(a, b)
    assert set(m["geometries"]) == {"x", "y"} and m["slices"] == [3]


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
     "sweeps[0].rho1.from", "must not exceed"),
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
    from rpr3alg.sweep import sweep_values
    vals = sweep_values(Fraction("0.05"), Fraction(50), Fraction("0.05"))
    assert len(vals) == 1000 and vals[-1] == 50 and vals[1] == Fraction(1, 10)

"""Config files read as text: numbers kept as the user wrote them, files merged in Snakemake's
order, every problem named by its file and line."""
from __future__ import annotations

from fractions import Fraction

import pytest

from rpr3alg.core.errors import ConfigFileError
from rpr3alg.workflow.config import settings
from rpr3alg.workflow.loader import given_with_slices, load_config, load_text_yaml, merge

from ..helpers import ROOT


def test_merge_replaces_lists_and_merges_mappings():
    a = {"geometries": {"x": {"A2x": "1"}}, "slices": [1, 2]}
    b = {"geometries": {"y": {"A2x": "2"}}, "slices": [3]}
    m = merge(a, b)
    assert set(m["geometries"]) == {"x", "y"} and m["slices"] == [3]



@pytest.mark.parametrize("text,line,rule", [
    ("slices: []\nmethod: paper\nslices: [1]\n", 3, "defines the key 'slices' twice (first on line 1)"),
    ("geometries:\n  paper: {A2x: 15.91, A3x: 0, A3y: 10, d1: 17.04, d2: 16.54, d3: 20.84, d1: 3}\n",
     2, "defines the key 'd1' twice"),
    ("slices: [\n  - {a: 1\n", 2, "is not valid YAML"),
    ("{\"slices\": [], \"slices\": []}", None, "defines the key 'slices' twice"),
    ("# only a comment\n", None, "is empty"),
    ("- a\n- b\n", None, "holds a list, not a mapping"),
])
def test_config_file_errors_name_the_file_and_line(tmp_path, text, line, rule):
    p = tmp_path / "study.yaml"
    p.write_text(text)
    with pytest.raises(ConfigFileError) as err:
        load_text_yaml(p)
    msg = str(err.value)
    assert msg.startswith(f"config file '{p}'") and rule in msg
    assert err.value.line == line



def test_missing_and_unreadable_config_files(tmp_path):
    with pytest.raises(ConfigFileError, match="does not exist"):
        load_text_yaml(tmp_path / "nope.yaml")
    with pytest.raises(ConfigFileError, match="is a directory"):
        load_text_yaml(tmp_path)
    (tmp_path / "latin1.yaml").write_bytes("method: caf\xe9\n".encode("latin-1"))
    with pytest.raises(ConfigFileError, match="is not UTF-8"):
        load_text_yaml(tmp_path / "latin1.yaml")



def test_json_config_keeps_numbers_as_text(tmp_path):
    p = tmp_path / "c.json"
    p.write_text('{"slices": [{"geometry": "paper", "rho1": 14.98}], "precision_digits": 40}')
    cfg = load_config([ROOT / "config" / "config.yaml", p])
    assert cfg["slices"] == [{"geometry": "paper", "rho1": "14.98"}]
    assert settings(cfg).slices[0].rho1 == Fraction(749, 50)



def test_the_file_that_gives_each_key_is_recorded(tmp_path):
    """Which config file set each key last (load_config's origins): a study's connect entries
    are its own when its file (or a later one) gives them; inherited from the workflow's config
    under a study that lists its own slices, they are not."""
    own = tmp_path / "own.yaml"
    own.write_text("slices: []\n")
    study = tmp_path / "study.yaml"
    study.write_text("slices: []\nconnect: []\n")
    for files, overrides, expected in (([ROOT / "config" / "config.yaml"], None, True),
                                       ([ROOT / "config" / "config.yaml", own], None, False),
                                       ([ROOT / "config" / "config.yaml", study], None, True),
                                       ([ROOT / "config" / "config.yaml", own],
                                        {"connect": []}, True)):
        origins = {}
        cfg = load_config(files, overrides, origins)
        assert cfg == load_config(files, overrides)
        assert origins["connect"] == (len(files) if overrides else 1 if files[-1] == study else 0)
        assert given_with_slices(origins, "connect") is expected, files

"""Property-based: configs drawn from the neighbourhood of valid ones (wrong types, extreme
magnitudes, odd names, missing and extra keys) either give settings whose paths Snakemake
accepts, or a ConfigError that names a key of the config; never another exception. A sample of
them goes through the real workflow: exit status, no traceback, the key named, nothing under
``results/``."""
from __future__ import annotations

import copy
import re
import shutil
import subprocess
import sys

import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings as hsettings, strategies as st

from rpr3alg.workflow.config import settings
from rpr3alg.workflow.folders import check_results_geometries
from rpr3alg.core.errors import ConfigError
from rpr3alg.core.exact import is_periodic_text

from ..helpers import PAPER, ROOT, SECOND

BASE = {
    "geometries": {"paper": dict(PAPER), "second": dict(SECOND)},
    "slices": [{"geometry": "paper", "rho1": "14.98"}, {"geometry": "second", "rho1": "5"}],
    "precision_digits": "40", "method": "kernel",
    "curves": {"tolerance": "auto"}, "modes": {"box": "auto", "resolution": "51"},
    "trajectories": [{"geometry": "paper", "rho1": "14.98", "cusp": "B", "radius": "0.5"}],
    "sweeps": [{"geometry": "paper", "rho1": {"from": "1", "to": "2", "step": "0.5"}}],
    "panels": [{"geometry": "paper", "rho1": ["2", "17"]}],
}
WILDCARD_RHO1 = re.search(r'rho1=r"([^"]+)"', (ROOT / "rules" / "common.smk").read_text()).group(1)

numbers = st.one_of(
    st.integers(-10**30, 10**30).map(str),
    st.decimals(allow_nan=False, allow_infinity=False, places=12).map(lambda d: format(d, "f")),
    st.builds(lambda m, e: f"{m}e{e}", st.integers(-999, 999), st.integers(-400, 400)),
    st.sampled_from(["0", "-0", "1e20", "14.33333333333333333333", "0.000000000000000000000001",
                     ".5", "5.", "1e-30", "1e6", "+3"]))
hostile = st.one_of(
    numbers, st.booleans(), st.none(), st.floats(allow_nan=True), st.text(max_size=30),
    st.lists(numbers, max_size=5), st.dictionaries(st.text(max_size=5), numbers, max_size=3),
    st.sampled_from(["auto", "paper", "kernel", "nan", ".inf", "x" * 300, "a/b", "a" * 25]))
names = st.one_of(st.from_regex(r"[A-Za-z0-9_-]{1,80}", fullmatch=True),
                  st.text(max_size=40), st.sampled_from(["studies", "-x", "b" * 21, "a" * 65]))


def _paths(node, prefix=()):
    """Every path (tuple of keys and indices) into the config."""
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _key(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


@st.composite
def mutated(draw):
    """``(config, mutated path)``: one to three mutations of a valid config."""
    cfg = copy.deepcopy(BASE)
    touched = []
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(cfg) if p]
        path = draw(st.sampled_from(paths))
        parent = cfg
        for p in path[:-1]:
            parent = parent[p]
        kind = draw(st.sampled_from(["replace", "delete", "extra", "rename"]))
        if kind == "replace":
            parent[path[-1]] = draw(hostile)
        elif kind == "delete":
            del parent[path[-1]]
        elif kind == "extra" and isinstance(parent, dict):
            parent[draw(names)] = draw(hostile)
        elif kind == "rename" and isinstance(parent, dict):
            parent[draw(names)] = parent.pop(path[-1])
        touched.append(path)
        if not isinstance(cfg, dict):
            break
    return cfg, touched


def _check(cfg, touched, tmp_path):
    try:
        s = settings(cfg)
        check_results_geometries(s, tmp_path / "results")
    except ConfigError as exc:
        assert f"'{exc.key}'" in str(exc)
        return "refused", exc
    # valid: every path the workflow will make is one Snakemake accepts
    for sl in s.slices:
        assert re.fullmatch(WILDCARD_RHO1, sl.rho1_text) and len(sl.rho1_text) <= 64
    for name in s.geometries:
        assert not is_periodic_text(name) and len(name) <= 64
    return "valid", s


@hsettings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                    HealthCheck.function_scoped_fixture])
@given(mutated())
def test_drawn_configs_are_valid_or_name_a_key(tmp_path, case):
    cfg, touched = case
    _check(cfg, touched, tmp_path)


@pytest.mark.workflow
@hsettings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture,
                                                                  HealthCheck.filter_too_much])
@given(mutated())
def test_drawn_bad_configs_stop_the_workflow_cleanly(tmp_path_factory, case):
    cfg, touched = case
    w = tmp_path_factory.mktemp("wf")
    verdict, what = _check(cfg, touched, w)
    assume(verdict == "refused")            # valid configs run in the other workflow tests
    for name in ("Snakefile", "rules", "config", "rpr3alg"):
        src = ROOT / name
        (shutil.copytree(src, w / name, ignore=shutil.ignore_patterns("__pycache__"))
         if src.is_dir() else shutil.copy(src, w / name))
    (w / "results").mkdir()
    (w / "results" / "keep.txt").write_text("untouched")
    (w / "drawn.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))   # same key order
    p = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--configfile",
                        "drawn.yaml", "--replace-workflow-config"], cwd=w, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode != 0 and "Traceback" not in p.stderr, p.stderr[-3000:]
    assert f"config key '{what.key}'" in p.stderr, p.stderr[-3000:]
    assert [x.name for x in (w / "results").iterdir()] == ["keep.txt"]

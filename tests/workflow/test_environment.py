"""The environments agree: envs/rpr3alg.yaml (snakemake --use-conda) holds the package's
dependencies with the lower bounds of pyproject.toml, and the Snakefile's min_version is
pyproject's snakemake bound."""
import re
import tomllib

import yaml

from ..helpers import ROOT


def _bounds(specs):
    out = {}
    for s in specs:
        m = re.fullmatch(r"\s*([A-Za-z0-9_.-]+)\s*(>=\s*[0-9.]+)?\s*", s)
        assert m, s
        out[m.group(1).lower()] = (m.group(2) or "").replace(" ", "")
    return out


def test_conda_environment_agrees_with_pyproject():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = _bounds(project["dependencies"])
    env = yaml.safe_load((ROOT / "envs" / "rpr3alg.yaml").read_text())
    conda = _bounds([d.replace(" ", "") for d in env["dependencies"] if isinstance(d, str)])
    # the jobs need the package's dependencies; snakemake and pygments run the workflow itself
    for name in set(wanted) - {"snakemake", "pygments"}:
        assert conda.get(name) == wanted[name], (name, conda.get(name), wanted[name])
    assert conda["python"] == project["requires-python"].replace(" ", "")


def test_min_version_is_the_pyproject_bound():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    # Snakemake is the workflow extra's (the library imports none)
    bound = _bounds(project["optional-dependencies"]["workflow"])["snakemake"].removeprefix(">=")
    assert f'min_version("{bound}")' in (ROOT / "Snakefile").read_text()

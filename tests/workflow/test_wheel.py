"""``pip install .`` from a wheel: the wheel holds every wing of the package, and its
``rpr3alg`` command works outside the repository (a config check and a stage)."""
from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from ..helpers import ROOT

pytestmark = pytest.mark.readme


def test_the_wheel_gives_a_working_command_outside_the_repository(tmp_path):
    wheels = tmp_path / "wheels"
    p = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", str(ROOT), "--no-deps",
                        "-w", str(wheels)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    wheel = next(wheels.glob("rpr3alg-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    for wing in ("core", "steps", "maps", "sweeps", "studies", "workflow"):
        assert f"rpr3alg/{wing}/__init__.py" in names, wing
    assert "rpr3alg/maps/connect.py" in names and "rpr3alg/notebook.py" in names
    site = tmp_path / "site"
    p = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                        str(site), str(wheel)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    away = tmp_path / "elsewhere"
    away.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    where = subprocess.run([sys.executable, "-c", "import rpr3alg; print(rpr3alg.__file__)"],
                           cwd=away, env=env, capture_output=True, text=True, timeout=120)
    assert Path(where.stdout.strip()).is_relative_to(site), where.stdout + where.stderr
    (away / "c.yaml").write_text("geometries:\n  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, "
                                 "d2: 0.9, d3: 0.4}\nslices:\n  - {geometry: second, rho1: 5}\n")
    command = site / "bin" / "rpr3alg"
    p = subprocess.run([str(command), "check-config", "c.yaml", "--workflow-config", "c.yaml"],
                       cwd=away, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "config OK" in p.stdout, p.stdout + p.stderr
    geo = '{"name": "second", "A2x": "3", "A3x": "1.1", "A3y": "2.7", "d1": "1.3", "d2": "0.9", "d3": "0.4"}'
    outs = {n: str(away / f"{n}.out") for n in ("F1", "E1", "J", "K", "K2", "DK", "equations",
                                                 "sidecar")}
    args = [str(command), "derive", "--geometry", geo]
    for n, path in outs.items():
        args += [f"--{n.replace('_', '-')}", path]
    p = subprocess.run(args, cwd=away, env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    import json
    side = json.loads(Path(outs["sidecar"]).read_text())
    assert side["stage"] == "derive" and side["versions"]["rpr3alg"] != "not installed"
    from rpr3alg.core.artifacts import read_poly
    from rpr3alg.core.polys import SLICE, degrees
    assert degrees(read_poly(outs["F1"], SLICE))["a"] == 4     # (16): quartic in tan(alpha/2)

"""Plain constants and functions the test modules share, imported as ``from ..helpers import X``
(a test module never imports another test module; fixtures live in ``conftest.py``)."""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from rpr3alg.core.artifacts import write_poly
from rpr3alg.core.geometry import Geometry

ROOT = Path(__file__).resolve().parents[1]          # the repository (the workflow's folder)
DATA = Path(__file__).resolve().parent / "data"     # the paper's reference data

PAPER = {"A2x": "15.91", "A3x": "0", "A3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84"}
SECOND = {"A2x": "3", "A3x": "1.1", "A3y": "2.7", "d1": "1.3", "d2": "0.9", "d3": "0.4"}

TOL = 0.05      # the tolerance of the traced curves (the ``traced`` fixture)


def scaled_geometry(g: Geometry, s: str) -> Geometry:
    """``g`` with every length multiplied by the decimal ``s`` (e.g. ``"1e-30"``)."""
    from rpr3alg.core.exact import canonical_decimal
    return Geometry.from_text(f"{g.name}_x{s}", {k: canonical_decimal(v * Fraction(s))
                                                 for k, v in g.values().items()})


def poly_file(tmp_path: Path, p, name: str = "Q.poly") -> Path:
    """``p`` written as the artifact ``tmp_path / name`` (no sidecar)."""
    path = tmp_path / name
    write_poly(path, name.split(".")[0], p, "test")
    return path


def workflow_artifacts(w: Path) -> dict[str, bytes]:
    """Every file under ``w/results`` except ``logs/`` and ``benchmarks/`` (they hold timings),
    for byte-for-byte comparisons of workflow runs."""
    out = {}
    for p in sorted((w / "results").rglob("*")):
        rel = p.relative_to(w)
        if p.is_file() and "logs" not in rel.parts and "benchmarks" not in rel.parts:
            out[str(rel)] = p.read_bytes()
    return out


def stage_outputs(stage: str, folder, **wildcards) -> dict[str, str]:
    """The outputs of ``stage`` (named as its run() keywords) as files of ``folder``, with the
    registry's file names (``wildcards`` fill names such as ``trajectory_{cusp}.csv``)."""
    from pathlib import Path

    from rpr3alg.workflow.stages import STAGES
    return {name: str(Path(folder) / Path(pattern).name.format(**wildcards))
            for name, pattern in STAGES[stage].outputs.items()}


def stage_command(stage: str, folder, *limits: str, **values) -> list[str]:
    """``python -m rpr3alg [limits] <stage> ...``: ``values`` for its inputs and parameters
    (lists for the ones that take several), its outputs as files of ``folder``."""
    import sys
    argv = [sys.executable, "-m", "rpr3alg", *limits, stage]
    for name, value in {**values, **stage_outputs(stage, folder)}.items():
        argv.append("--" + name.replace("_", "-"))
        argv += [str(v) for v in value] if isinstance(value, list) else [str(value)]
    return argv

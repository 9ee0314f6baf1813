"""The documentation: Sphinx builds it with warnings as errors (executing the tutorial notebook,
whose cells assert that its figure is the workflow's), it covers every config key, every artifact
and its columns, and every public name."""
from __future__ import annotations

import html
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rpr3alg.workflow.config import CONTRACT
from rpr3alg.workflow.stages import STAGES, artifact

from .helpers import ROOT


def test_docs_build_with_warnings_as_errors_and_cover_every_key_and_artifact(built):
    out = built
    config = (out / "config.html").read_text()
    for key in CONTRACT:
        assert f">{key}<" in config.replace("<span class=\"pre\">", "").replace("</span>", ""), key
    artifacts = (out / "artifacts.html").read_text().replace("<span class=\"pre\">", "").replace(
        "</span>", "")
    for stage in STAGES.values():
        for pattern in stage.outputs.values():
            assert pattern.replace("{", "{").split("/")[-1] in artifacts, pattern
    assert "Manipulator" in (out / "api.html").read_text()


def test_the_tutorial_notebook_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(ROOT / "docs" / "tutorial.ipynb", as_version=4)
    # the kernel is this interpreter's (ipykernel's kernel.json runs "python" from PATH)
    os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ["PATH"]
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()                  # raises on the first cell that fails (its asserts too)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    # each figure shown once: the cells that draw one (plot(), plot_cspace()) have one image
    for c in nb.cells:
        if c.cell_type == "code":
            images = sum("image/png" in o.get("data", {}) for o in c.get("outputs", []))
            draws = c.source.count(".plot(") + c.source.count(".plot_cspace(")
            assert images == min(draws, 1), (c.source, images)
    # the stages' log lines are not printed in the cells
    streams = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "digits_used" not in streams and "rpr3alg" not in streams.lower(), streams[:500]


def _text(html: str) -> str:
    return html.replace("<span class=\"pre\">", "").replace("</span>", "")


def _public_names() -> list[str]:
    """The public API: every public function and class of the notebook module with their
    public members, and every stage's function (the registry's)."""
    import inspect

    from rpr3alg import notebook
    names = []
    for name, obj in vars(notebook).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != notebook.__name__:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            names.append(f"rpr3alg.notebook.{name}")
        if inspect.isclass(obj):
            names += [f"rpr3alg.notebook.{name}.{m}" for m in vars(obj) if not m.startswith("_")]
    names += [f"rpr3alg.{st.module}.{st.function(n)}" for n, st in STAGES.items()]
    return names


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs") / "html"
    p = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-q", "-b", "html",
                        str(ROOT / "docs"), str(out)], capture_output=True, text=True,
                       timeout=1200)
    assert p.returncode == 0, p.stderr[-3000:]
    return out


def test_every_public_name_and_every_artifact_column_is_documented(built):
    api = (built / "api.html").read_text()
    missing = [n for n in _public_names() if f'id="{n}"' not in api]
    assert not missing, f"not in the API page: {missing}"
    for n in ("rpr3alg.notebook.Manipulator.sweep", "rpr3alg.notebook.Manipulator.explorer"):
        assert f'id="{n}"' in api
    # the page's text as a reader sees it (entities and typographic quotes undone)
    artifacts = html.unescape(_text((built / "artifacts.html").read_text())).replace("\u2019", "'")
    for name, st in STAGES.items():
        for out, pattern in st.outputs.items():
            assert pattern in artifacts, pattern
            art = artifact(name, out)
            assert art.meaning and art.meaning.split()[0] in artifacts
            for col, meaning in art.columns:
                assert f">{col}<" in artifacts and meaning, (pattern, col)


def test_the_pages_render_the_mathematics_and_the_executed_tutorial(built):
    maths = (built / "mathematics.html").read_text()
    assert maths.count('class="math') >= 20 and "(18)" in maths
    tutorial = (built / "tutorial.html").read_text()
    images = [p for p in (built / "_images").glob("output_*.png")]
    assert len(images) >= 2 and all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in images)
    assert tutorial.count("<img") >= 2 and "notebook-output" in tutorial
    assert "<table" in tutorial                    # the DataFrames' outputs, as tables
    index = (built / "index.html").read_text()
    assert "&#169;." not in index and "The rpr3alg developers" in index


def test_declared_columns_are_those_the_stages_write(tmp_path):
    """The columns the registry declares (and the docs list) against the files a slice's
    stages write, and against every ``*COLUMNS`` constant of the stages' modules."""
    import csv
    import importlib

    import rpr3alg
    m = rpr3alg.Manipulator.from_text("paper", workdir=tmp_path, A2x="15.91", A3x="0",
                                      A3y="10", d1="17.04", d2="16.54", d3="20.84")
    s = m.slice("14.98", route="kernel", digits=40)
    checked = 0
    for stage in ("factor", "roots", "backsub", "cusps", "curves", "modes"):
        for out, path in s.artifacts(stage).items():
            if path.suffix == ".csv":
                with open(path, newline="") as f:
                    header = next(csv.reader(f))
                assert header == [c for c, _ in artifact(stage, out).columns], (stage, out)
                checked += 1
    assert checked == 11
    by_module: dict[str, list[list[str]]] = {}     # a module may run several stages
    for name, st in STAGES.items():
        by_module.setdefault(st.module, []).extend(
            [c for c, _ in artifact(name, o).columns] for o in st.outputs)
    for module_name, declared in by_module.items():
        if module_name == "maps.table":          # the LaTeX table's columns, not a CSV's
            continue
        module = importlib.import_module(f"rpr3alg.{module_name}")
        for const, cols in vars(module).items():
            if not const.endswith("COLUMNS") or not isinstance(cols, (list, tuple)):
                continue
            cols = list(cols)
            assert any(cols == d[k:k + len(cols)] for d in declared
                       for k in range(len(d))), (module_name, const)

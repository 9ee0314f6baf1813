"""The reference pages of the documentation, generated from what the code declares once: the
config contract (:data:`rpr3alg.workflow.config.CONTRACT`) and the stage registry
(:data:`rpr3alg.workflow.stages.STAGES`), so that the docs cover every key and every artifact.

>>> "connect[].limits" in config_reference()
True
"""
from __future__ import annotations

import base64
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

from .workflow.config import CONTRACT, REQUIRED
from .workflow.stages import STAGES, artifact


def _cell(text: object) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _default(key) -> str:
    d = CONTRACT[key].default
    if d is REQUIRED:
        return "required"
    if d is None:
        return "none"
    return f"``{d}``" if d not in ([], {}) else "empty"


def config_reference() -> str:
    """Every config key: its kind, default, range or choices (with the unit), and what it means
    (reStructuredText)."""
    lines = [".. list-table::", "   :header-rows: 1", "   :widths: 22 10 12 14 42", "",
             "   * - key", "     - kind", "     - default", "     - range", "     - meaning"]
    for key, k in CONTRACT.items():
        rng = (", ".join(k.choices) if k.choices else
               f"{k.lo} to {k.hi}" if k.lo is not None else "")
        if rng and k.unit:
            rng += f" ({k.unit})"
        lines += [f"   * - ``{key}``", f"     - {k.kind}", f"     - {_default(key)}",
                  f"     - {_cell(rng)}", f"     - {_cell(k.help)}"]
    return "\n".join(lines) + "\n"


def _literal(text: str) -> str:
    return f"``{text}``"


def artifact_reference() -> str:
    """Every artifact a stage writes, stage by stage: its path pattern, what it holds and, for
    a table, every column with its meaning (:data:`rpr3alg.workflow.stages.ARTIFACTS`)."""
    lines: list[str] = []
    for name, st in STAGES.items():
        title = f"{name}: {st.help}"
        lines += [title, "-" * len(title), "",
                  f"Module :mod:`rpr3alg.{st.module}`, command ``rpr3alg {name}``.", "",
                  ".. list-table::", "   :header-rows: 1", "   :widths: 40 60", "",
                  "   * - path", "     - holds"]
        tables = []
        for out, pattern in st.outputs.items():
            art = artifact(name, out)
            lines += [f"   * - {_literal(pattern)}", f"     - {_cell(art.meaning)}"]
            if art.columns:
                tables.append((pattern, art))
        lines.append("")
        for pattern, art in tables:
            lines += [f"Columns of {_literal(pattern.split('/')[-1])}:", "",
                      ".. list-table::", "   :header-rows: 1", "   :widths: 25 75", "",
                      "   * - column", "     - meaning"]
            for col, meaning in art.columns:
                lines += [f"   * - {_literal(col)}", f"     - {_cell(meaning)}"]
            lines.append("")
    return "\n".join(lines) + "\n"


def stage_reference() -> str:
    """Every stage's function (``run()`` of its module, or ``run_<stage>``), with its
    arguments as the registry declares them: the inputs (outputs of earlier stages), the
    parameters and the outputs it writes (reStructuredText, for the API page)."""
    lines: list[str] = []
    for name, st in STAGES.items():
        target = f"rpr3alg.{st.module}.{st.function(name)}"
        title = f"Stage ``{name}``"
        lines += [title, "~" * len(title), "", f".. autofunction:: {target}", "",
                  f"{_cell(st.help)[:1].upper()}{_cell(st.help)[1:]}. Its keyword arguments "
                  "(as the command line's options, ``--name-with-dashes``):", "",
                  ".. list-table::", "   :header-rows: 1", "   :widths: 20 15 65", "",
                  "   * - argument", "     - kind", "     - what"]
        for arg, src in st.inputs.items():
            many = " (a list of files)" if len(src) == 3 else ""
            lines += [f"   * - ``{arg}``", "     - input",
                      f"     - {_literal(output_path_of(src[0], src[1]))}, of stage "
                      f"``{src[0]}``{many}"]
        for arg, prm in st.params.items():
            lines += [f"   * - ``{arg}``", "     - parameter",
                      f"     - {_cell(prm.help) or _cell(prm.convert.__name__)}"
                      + (f" (from ``{prm.source}``)" if prm.source else "")]
        for arg, pattern in st.outputs.items():
            lines += [f"   * - ``{arg}``", "     - output",
                      f"     - {_literal(pattern)}: {_cell(artifact(name, arg).meaning)}"]
        lines.append("")
    return "\n".join(lines) + "\n"


def output_path_of(stage: str, output: str) -> str:
    """The path pattern of ``output`` of ``stage``."""
    return STAGES[stage].outputs[output]


def write_reference_pages(folder: str | Path) -> None:
    """``config_keys.rst``, ``artifacts_table.rst`` and ``api_stages.rst`` in ``folder``
    (included by the docs)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in (("config_keys.rst", config_reference()),
                       ("artifacts_table.rst", artifact_reference()),
                       ("api_stages.rst", stage_reference())):
        path = folder / name
        if not path.exists() or path.read_text() != text:
            path.write_text(text)


# --- the tutorial: the notebook executed and rendered into a page -----------------------------

def _inline_md(text: str) -> str:
    """Markdown's inline code, bold, emphasis and links as reStructuredText.

    >>> _inline_md("the `joint.png` of [the docs](https://x.org), **bold**")
    'the ``joint.png`` of `the docs <https://x.org>`_, **bold**'
    """
    parts = re.split(r"(`[^`]+`)", text)
    out = ""
    for k, part in enumerate(parts):
        if k % 2:
            # reStructuredText wants a break between a literal and a word character
            out += ("\\ " if re.search(r"\w\Z", out) else "") + f"``{part[1:-1]}``"
            if k + 1 < len(parts) and re.match(r"\w", parts[k + 1]):
                out += "\\ "
        else:
            out += re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r"`\1 <\2>`_", part)
    return out


def markdown_to_rst(text: str, level: int = 0) -> str:
    """The markdown of a notebook cell (headings, paragraphs, lists, fenced code, inline
    markup) as reStructuredText; ``#`` is the page title when ``level`` is 0.

    >>> print(markdown_to_rst("# T\\n\\nSee `x`.\\n\\n## Part"))
    T
    =
    <BLANKLINE>
    See ``x``.
    <BLANKLINE>
    Part
    ----
    <BLANKLINE>
    """
    out: list[str] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        m = re.match(r"^(#+)\s+(.*)", line)
        if m:
            title = _inline_md(m.group(2).strip())
            out += [title, "=-~^\""[min(len(m.group(1)) - 1 + level, 4)] * len(title), ""]
            i += 1
        elif line.startswith("```"):
            lang = line[3:].strip() or "text"
            body = []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            i += 1
            out += [f".. code-block:: {lang}", ""] + [f"   {b}" if b else "" for b in body] + [""]
        else:
            para = []
            while i < len(lines) and lines[i].strip() and not re.match(r"^(#+\s|```)", lines[i]):
                para.append(lines[i])
                i += 1
            if para:
                out += _inline_md("\n".join(para)).splitlines() + [""]
            else:
                i += 1
    return "\n".join(out).rstrip("\n") + "\n"


def _indented(text: str) -> list[str]:
    return [f"   {line}" if line.strip() else "" for line in text.rstrip("\n").splitlines()]


def _output_rst(output: dict, image: Path, image_ref: str) -> list[str]:
    """One output of a code cell: a PNG (written to ``image``), an HTML table, or text."""
    kind = output.get("output_type")
    if kind == "stream":
        return [".. code-block:: text", ""] + _indented(output.get("text", "")) + [""]
    if kind == "error":
        raise RuntimeError("the tutorial notebook failed: " + output.get("ename", "") + ": "
                           + output.get("evalue", ""))
    data = output.get("data", {})
    if "image/png" in data:
        image.parent.mkdir(parents=True, exist_ok=True)
        image.write_bytes(base64.b64decode(data["image/png"]))
        return [f".. image:: {image_ref}", "   :class: notebook-output", ""]
    if "text/html" in data:
        html = data["text/html"]
        html = html if isinstance(html, str) else "".join(html)
        block = f'<div class="notebook-output">{html}</div>'
        return [".. raw:: html", ""] + _indented(block) + [""]
    if "text/plain" in data:
        text = data["text/plain"]
        text = text if isinstance(text, str) else "".join(text)
        return [".. code-block:: text", ""] + _indented(text) + [""]
    return []


def execute_notebook(path: str | Path, workdir: str | Path, timeout: int = 900):
    """The notebook at ``path`` executed in ``workdir`` by nbclient with this interpreter's
    kernel (the first cell that fails raises, naming it)."""
    import nbclient   # the docs extra: the package needs neither
    import nbformat
    nb = nbformat.read(str(path), as_version=4)
    # ipykernel's kernel spec runs "python" from PATH: this interpreter's
    os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")
    client = nbclient.NotebookClient(nb, timeout=timeout, kernel_name="python3",
                                     resources={"metadata": {"path": str(workdir)}})
    client.execute()
    return nb


def notebook_page(nb, folder: str | Path, stem: str, ref: str) -> str:
    """An executed notebook ``nb`` as a reStructuredText page: its markdown as text, its code
    as Python blocks, and each cell's outputs (PNGs written to ``folder/stem_N.png``, shown as
    ``ref/stem_N.png``; HTML tables as raw HTML; text as literal blocks)."""
    lines: list[str] = []
    n = 0
    for cell in nb.cells:
        src = cell.source if isinstance(cell.source, str) else "".join(cell.source)
        if cell.cell_type == "markdown":
            lines += markdown_to_rst(src).splitlines() + [""]
        elif cell.cell_type == "code":
            lines += [".. code-block:: python", ""] + _indented(src) + [""]
            shown = set()
            for output in cell.get("outputs", []):
                png = output.get("data", {}).get("image/png")
                if png is not None and png in shown:
                    continue            # a figure both displayed and returned: shown once
                shown.add(png)
                n += 1
                lines += _output_rst(output, Path(folder) / f"{stem}_{n}.png",
                                     f"{ref}/{stem}_{n}.png")
    return "\n".join(lines) + "\n"


def write_tutorial_page(notebook: str | Path, folder: str | Path) -> Path:
    """Execute ``notebook`` (in a temporary folder) and write its page, ``tutorial.rst``, with
    its images into ``folder`` (the docs' ``_generated``): the page the docs include."""
    folder = Path(folder)
    images = folder / "tutorial"
    shutil.rmtree(images, ignore_errors=True)
    with tempfile.TemporaryDirectory() as tmp:
        nb = execute_notebook(notebook, tmp)
    text = notebook_page(nb, images, "output", f"/{folder.name}/tutorial")
    page = folder / "tutorial.rst"
    page.write_text(text)
    return page

"""The reference pages of the documentation, generated from what the code declares once: the
config contract (:data:`rpr3alg.workflow.config.CONTRACT`) and the stage registry
(:data:`rpr3alg.workflow.stages.STAGES`), so that the docs cover every key and every artifact.

>>> "connect[].limits" in config_reference()
True
"""
from __future__ import annotations

from pathlib import Path

from .workflow.config import CONTRACT, REQUIRED
from .workflow.stages import STAGES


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
    """Every config key: its default, range or choices, and what it means (reStructuredText)."""
    lines = [".. list-table::", "   :header-rows: 1", "   :widths: 22 12 14 52", "",
             "   * - key", "     - default", "     - range", "     - meaning"]
    for key, k in CONTRACT.items():
        rng = (", ".join(k.choices) if k.choices else
               f"{k.lo} to {k.hi}" if k.lo is not None else "")
        lines += [f"   * - ``{key}``", f"     - {_default(key)}", f"     - {_cell(rng)}",
                  f"     - {_cell(k.help)}"]
    return "\n".join(lines) + "\n"


def artifact_reference() -> str:
    """Every artifact a stage writes: its path pattern, the stage and what the stage does."""
    lines = [".. list-table::", "   :header-rows: 1", "   :widths: 45 15 40", "",
             "   * - path", "     - stage", "     - the stage"]
    for name, st in STAGES.items():
        for out, pattern in st.outputs.items():
            lines += [f"   * - ``{pattern}``", f"     - ``{name}`` (``{out}``)",
                      f"     - {_cell(st.help)}"]
    return "\n".join(lines) + "\n"


def write_reference_pages(folder: str | Path) -> None:
    """``config_keys.rst`` and ``artifacts_table.rst`` in ``folder`` (included by the docs)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in (("config_keys.rst", config_reference()),
                       ("artifacts_table.rst", artifact_reference())):
        path = folder / name
        if not path.exists() or path.read_text() != text:
            path.write_text(text)

"""``python -m rpr3alg inspect PATH``: a short, readable summary of any artifact."""
from __future__ import annotations

import json
from pathlib import Path


def _poly_summary(path: Path) -> str:
    head = [line[2:] for line in path.read_text(encoding="utf-8").splitlines()
            if line.startswith("# ")]
    return "\n".join([f"{path}: polynomial"] + [f"  {line}" for line in head])


def _table_summary(path: Path) -> str:
    import pandas as pd
    frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    wide = [c for c in frame.columns if c in ("polynomial", "a", "t", "E1")
            or c.endswith("_ball")]
    shown = frame.drop(columns=wide)
    lines = [f"{path}: table, {len(frame)} row(s), columns {', '.join(frame.columns)}"]
    if wide:
        lines.append(f"  (not shown: {', '.join(wide)})")
    with pd.option_context("display.max_rows", 60, "display.width", 160):
        lines.append(shown.to_string(index=False) if len(frame) else "  (empty)")
    return "\n".join(lines)


def _json_summary(path: Path) -> str:
    doc = json.loads(path.read_text(encoding="utf-8"))
    lines = [f"{path}: sidecar of stage {doc.get('stage')}"]
    for key in ("parameters", "summary", "versions"):
        lines.append(f"  {key}: {json.dumps(doc.get(key, {}), sort_keys=True)}")
    return "\n".join(lines)


def summary(path: str) -> str:
    """Summary of a ``.poly``, ``.csv``, ``.json`` or text artifact."""
    p = Path(path)
    if not p.exists():
        return f"{path}: no such artifact"
    if p.suffix == ".poly":
        return _poly_summary(p)
    if p.suffix == ".csv":
        return _table_summary(p)
    if p.suffix == ".json":
        return _json_summary(p)
    text = p.read_text(encoding="utf-8").splitlines()
    return "\n".join([f"{path}: text, {len(text)} lines"] + text[:20])

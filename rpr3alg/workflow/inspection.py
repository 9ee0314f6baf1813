"""``python -m rpr3alg inspect PATH``: a short, readable summary of any artifact.

A path that is not a readable artifact (missing, a directory, a figure or another binary file,
an empty table, text that is not UTF-8, broken JSON, a truncated polynomial) raises an
:class:`~rpr3alg.core.errors.ArtifactError` whose one-line message names the file and what to do; so
does an artifact whose checksum differs from the one recorded by the sidecar (a ``*.json`` of
the same directory) that lists it among its ``outputs``.
"""
from __future__ import annotations

import io
import json
import re
import struct
from pathlib import Path

from ..core.artifacts import (POLYS_COUNT, RERUN, header_variables, listing_sidecars, read_json,
                        read_poly, read_polys, read_text_artifact, sha256)
from ..core.errors import ArtifactError

_LISTED = 25  # names shown for a directory


def _size(n: int) -> str:
    return f"{n} bytes" if n < 1000 else f"{n / 1000:.1f} kB" if n < 10**6 else f"{n / 1e6:.1f} MB"


def _svg_dimensions(head: bytes) -> str:
    m = re.search(rb"<svg\b[^>]*>", head)
    if not m:
        return ""
    tag = m.group(0)
    w = re.search(rb'\bwidth="([^"]+)"', tag)
    h = re.search(rb'\bheight="([^"]+)"', tag)
    return f", {w.group(1).decode()} x {h.group(1).decode()}" if w and h else ""


def _binary_kind(p: Path, head: bytes) -> str | None:
    """What a file that is no text artifact is (``None`` for text)."""
    size = _size(p.stat().st_size)
    if head.startswith(b"\x89PNG\r\n\x1a\n") and head[12:16] == b"IHDR":
        w, h = struct.unpack(">II", head[16:24])
        return f"a figure (PNG image, {w} x {h} pixels, {size})"
    if head[:6] in (b"GIF87a", b"GIF89a"):
        w, h = struct.unpack("<HH", head[6:10])
        return f"a figure (GIF image or animation, {w} x {h} pixels, {size})"
    if head.startswith(b"\xff\xd8\xff"):
        return f"a figure (JPEG image, {size})"
    text_head = head.lstrip()
    if p.suffix.lower() == ".svg" or (text_head.startswith((b"<?xml", b"<svg", b"<!DOCTYPE svg"))
                                      and b"<svg" in head):
        return f"a figure (SVG image{_svg_dimensions(head)}, {size})"
    if head.startswith(b"%PDF"):
        return f"a PDF document ({size})"
    if head.startswith(b"PK\x03\x04"):
        return f"a ZIP archive ({size})"
    if head.startswith(b"\x1f\x8b"):
        return f"a gzip-compressed file ({size})"
    if b"\x00" in head:
        return f"a binary file of unknown kind ({size})"
    return None


def _directory(p: Path, path: str) -> ArtifactError:
    names = sorted(q.name + ("/" if q.is_dir() else "") for q in p.iterdir()
                   if not q.name.startswith("."))
    if not names:
        return ArtifactError(f"{path}: is a directory (empty), not an artifact: give the path of "
                             "a file")
    shown = ", ".join(names[:_LISTED]) + (f" and {len(names) - _LISTED} more"
                                          if len(names) > _LISTED else "")
    return ArtifactError(f"{path}: is a directory, not an artifact: inspect one of its "
                         f"{len(names)} entries: {shown}")


def sidecar_check(path: str) -> str:
    """Compare the file's checksum with every sidecar of its directory that lists it (by file
    name) among its ``outputs``: a line saying which sidecar it matches, or ArtifactError."""
    p = Path(path)
    listed = listing_sidecars(p)
    if not listed:
        return "checksum: no sidecar in its directory lists it"
    digest = sha256(p)
    for sc, _, want in listed:
        if digest != want:
            raise ArtifactError(f"{path}: does not match the sidecar {p.parent / sc.name} "
                                f"(changed or damaged after it was made): {RERUN}")
    return "checksum: matches its sidecar " + ", ".join(str(p.parent / sc.name)
                                                        for sc, _, _ in listed)


def _poly_summary(p: Path, path: str) -> str:
    import flint
    text = read_text_artifact(p)
    if not text.strip():
        raise ArtifactError(f"{path}: empty file, not a polynomial: {RERUN}")
    variables = header_variables(text)
    if not variables:
        raise ArtifactError(f"{path}: no '# variables:' header line, so not a polynomial "
                            f"rpr3alg wrote (or a damaged header): {RERUN}")
    ctx = flint.fmpq_mpoly_ctx.get(variables, "lex")
    if text.startswith(POLYS_COUNT):
        ps = read_polys(p, ctx)
        checked = (f"checked: {len(ps)} polynomial(s), {sum(len(q) for q in ps)} terms in all, "
                   "as their headers say")
    else:
        checked = f"checked: {len(read_poly(p, ctx))} terms, as its header says"
    head = [line[2:] for line in text.splitlines() if line.startswith("# ")]
    return "\n".join([f"{path}: polynomial"] + [f"  {line}" for line in head + [checked]])


def _table_summary(p: Path, path: str) -> str:
    import pandas as pd
    text = read_text_artifact(p)
    if not text.strip():
        raise ArtifactError(f"{path}: empty table (no header line, {_size(len(text))}): {RERUN}")
    try:
        frame = pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ArtifactError(f"{path}: not a well-formed CSV table ({reason}): {RERUN}") from None
    wide = [c for c in frame.columns if c in ("polynomial", "a", "t", "E1")
            or c.endswith("_ball")]
    shown = frame.drop(columns=wide)
    lines = [f"{path}: table, {len(frame)} row(s), columns {', '.join(frame.columns)}"]
    if wide:
        lines.append(f"  (not shown: {', '.join(wide)})")
    with pd.option_context("display.max_rows", 60, "display.width", 160):
        lines.append(shown.to_string(index=False) if len(frame) else "  (empty)")
    return "\n".join(lines)


def _json_summary(p: Path, path: str) -> str:
    doc = read_json(p)
    if isinstance(doc, dict) and "stage" in doc:
        lines = [f"{path}: sidecar of stage {doc.get('stage')}"]
        for key in ("parameters", "summary", "versions"):
            lines.append(f"  {key}: {json.dumps(doc.get(key, {}), sort_keys=True)}")
        outputs = doc.get("outputs") if isinstance(doc.get("outputs"), dict) else {}
        changed = [Path(str(k)).name for k, want in outputs.items()
                   if (p.parent / Path(str(k)).name).is_file()
                   and sha256(p.parent / Path(str(k)).name) != want]
        missing = [Path(str(k)).name for k in outputs if not (p.parent / Path(str(k)).name).is_file()]
        lines.append(f"  outputs: {len(outputs)} listed"
                     + (f"; changed since: {', '.join(changed)}" if changed else "")
                     + (f"; missing: {', '.join(missing)}" if missing else "")
                     + ("; all match their checksums" if outputs and not changed and not missing
                        else ""))
        return "\n".join(lines)
    if isinstance(doc, dict):
        return "\n".join([f"{path}: JSON document, {len(doc)} key(s)"]
                         + [f"  {k}: {json.dumps(v, sort_keys=True)[:150]}" for k, v in doc.items()])
    return f"{path}: JSON {type(doc).__name__}: {json.dumps(doc)[:150]}"


def _text_summary(p: Path, path: str) -> str:
    text = read_text_artifact(p).splitlines()
    return "\n".join([f"{path}: text, {len(text)} lines"] + text[:20])


def summary(path: str) -> str:
    """Summary of a ``.poly``, ``.csv``, ``.json`` or text artifact, with its checksum compared
    to its sidecar's; :class:`ArtifactError` for anything else (see the module's docstring)."""
    p = Path(path)
    if not p.exists():
        raise ArtifactError(f"{path}: no such file: check the path (artifacts are under "
                            "results/GEOMETRY/), or run the workflow that makes it")
    if p.is_dir():
        raise _directory(p, path)
    try:
        with open(p, "rb") as f:
            head = f.read(4096)
    except OSError as exc:
        raise ArtifactError(f"{path}: cannot be read ({exc.strerror})") from None
    kind = _binary_kind(p, head)
    if kind:
        hint = "; open it with an image viewer" if kind.startswith("a figure") else ""
        raise ArtifactError(f"{path}: {kind}, not a text artifact to summarise; "
                            f"{sidecar_check(path)}{hint}")
    suffix = p.suffix.lower()
    body = (_poly_summary if suffix == ".poly" else _table_summary if suffix == ".csv"
            else _json_summary if suffix == ".json" else _text_summary)(p, path)
    check = sidecar_check(path)
    if suffix == ".json" and " sidecar of stage " in body.splitlines()[0] and "no sidecar" in check:
        return body  # a sidecar: its own outputs line says what it checks
    return body + "\n  " + check

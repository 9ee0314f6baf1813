"""``python -m rpr3alg inspect PATH``: a short, readable summary of any artifact.

A path that is not a readable artifact (missing, a directory, a figure or another binary file,
an empty table, text that is not UTF-8, broken JSON, a truncated polynomial) raises an
:class:`~rpr3alg.core.errors.ArtifactError` whose one-line message names the file and what to do; so
does an artifact whose checksum differs from the one recorded by the sidecar (a ``*.json`` of
the same directory, or of the one above for a stage's subfolder such as ``connect/``) that lists
it among its ``outputs``, or whose sidecar records another slice or geometry than its folder's.

``python -m rpr3alg verify FOLDER`` applies the same checks to every artifact under a folder
(:func:`verify`).
"""
from __future__ import annotations

import io
import json
import os
import re
import struct
from pathlib import Path

from ..core.artifacts import (POLYS_COUNT, RERUN, header_variables, listing_sidecars,
                              parameter_differences, read_json, read_poly, read_polys,
                              read_sidecar, read_text_artifact, recorded_parameters, sha256,
                              sidecar_doc, sidecar_files, slice_of)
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
                         f"{len(names)} entries: {shown} (or check every artifact under it: "
                         f"python -m rpr3alg verify {path})")


def geometry_record(folder: str | Path) -> tuple[Path, dict] | None:
    """The record of the geometry whose results hold ``folder``: ``NAME/derive/derive.json``
    of the geometry's folder ``NAME`` (``folder`` itself, or the folder of a slice, of
    ``derive/`` or ``sweep/``, or a slice's subfolder). None where there is none (studies, a
    loose file); :class:`ArtifactError` for a damaged one."""
    base = Path(folder)
    for _ in range(3):
        record = base / "derive" / "derive.json"
        if record.is_file():
            doc = sidecar_doc(record)
            params = doc.get("parameters") if doc else None
            if not isinstance(params, dict) or not isinstance(params.get("geometry"), dict):
                raise ArtifactError(f"{record}: the geometry record of {base} is damaged, so "
                                    f"nothing in {base} can be matched with its geometry: "
                                    f"delete {base} (or move it away) and rerun the workflow")
            return record, doc
        base = Path(os.path.normpath(base / ".."))
    return None


def check_parameters(sc: Path, doc: dict, record_needed: bool = False,
                     subject: str | Path | None = None) -> None:
    """Refuse a sidecar made for another slice or geometry than the folder it lies in: the
    ``rho1`` it records (or that of the folder it was written in) against its slice folder's,
    the geometry it records against the geometry record (:func:`geometry_record`).
    ``record_needed``: a sidecar of a slice's folder (or ``sweep/``) without a geometry record
    is refused too, as the config refuses such a folder. :class:`ArtifactError` naming it (or
    ``subject``, a file the sidecar lists)."""
    recorded = recorded_parameters(doc)
    folder = sc.parent
    checks = [({"rho1": slice_of(folder)}, f"its folder {folder}")] if slice_of(folder) else []
    found = geometry_record(folder)
    if found is not None:
        record, rdoc = found
        checks.append(({k: rdoc["parameters"][k] for k in ("geometry", "h2")
                        if k in rdoc["parameters"]}, f"the geometry record {record}"))
    elif record_needed and (slice_of(folder) or folder.name == "sweep"):
        raise ArtifactError(f"{sc}: cannot be matched with a geometry: the geometry folder "
                            f"{folder.parent} has no record of its geometry (derive/derive.json "
                            f"is missing); delete {folder.parent} (or move it away) and rerun "
                            "the workflow")
    for expected, where in checks:
        diffs = parameter_differences(recorded, expected)
        if diffs:
            whose = "it records" if subject is None else f"its sidecar {sc} records"
            raise ArtifactError(
                f"{subject or sc}: made for another slice or geometry: {whose} "
                f"{'; '.join(f'{a} where {where} has {b}' for a, b in diffs)}: copied or moved "
                f"here from another slice or geometry, so not vouched for: delete {sc} and the "
                "files it lists, and rerun the workflow (Snakemake remakes them)")


def sidecar_state(sc: Path, doc: dict, digest=sha256) -> tuple[dict[Path, str], list[Path],
                                                                list[Path]]:
    """The outputs a sidecar lists (where they are now, with their recorded sha256), those
    changed since and those missing (``digest``: the checksum of a file)."""
    outputs = sidecar_files(sc, doc)
    missing = [f for f, _ in outputs.items() if not f.is_file()]
    changed = [f for f, want in outputs.items() if f.is_file() and digest(f) != want]
    return outputs, changed, missing


def sidecar_check(path: str, strict: bool = False) -> str:
    """Compare the file's checksum with every sidecar that lists it among its ``outputs`` (in
    its folder, or the one above for a stage's subfolder such as ``connect/``), and the
    parameters those sidecars record with the folder's (:func:`check_parameters`): a line
    saying which sidecar it matches, or ArtifactError. ``strict``: a file no sidecar lists is
    refused too (``verify``)."""
    p = Path(path)
    listed = listing_sidecars(p)
    if not listed:
        if strict:
            raise ArtifactError(f"{path}: no sidecar lists it, so nothing vouches for it (not "
                                "made by a rpr3alg stage, or its sidecar was deleted): delete it "
                                "and rerun the workflow (Snakemake remakes it)")
        return "checksum: no sidecar in its directory lists it"
    digest = sha256(p)
    for sc, _, want in listed:
        if digest != want:
            raise ArtifactError(f"{path}: does not match the sidecar {sc} "
                                f"(changed or damaged after it was made): {RERUN}")
    for sc, doc, _ in listed:
        check_parameters(sc, doc, subject=path)
    return "checksum: matches its sidecar " + ", ".join(str(sc) for sc, _, _ in listed)


def _check_sidecar(sc: Path, doc: dict, root: Path, digest) -> None:
    """A sidecar met by ``verify``: its parameters those of its folder and geometry record, its
    outputs present with their checksums, the inputs it records under ``root`` unchanged."""
    check_parameters(sc, doc, record_needed=True)
    _, changed, missing = sidecar_state(sc, doc, digest)
    if missing:
        raise ArtifactError(f"{sc}: lists {missing[0]}, which is missing: rerun the workflow "
                            "(Snakemake remakes it)")
    if changed:
        raise ArtifactError(f"{changed[0]}: does not match the sidecar {sc} (changed or damaged "
                            f"after it was made): {RERUN}")
    under = os.path.abspath(root) + os.sep
    for f, want in sidecar_files(sc, doc, "inputs").items():
        if os.path.abspath(f).startswith(under) and f.is_file() and digest(f) != want:
            raise ArtifactError(f"{sc}: made from another version of {f} (its checksum differs "
                                "from the one recorded), so what it lists is out of date: "
                                f"rerun its stage with --forcerun {doc['stage']}")


def verify(path: str) -> str:
    """``python -m rpr3alg verify PATH``: every artifact under the folder ``PATH`` checked
    against its sidecar, with inspect's checks: each sidecar's outputs present with the
    checksums it recorded, its parameters those of its folder (the slice's ``rho1``) and of its
    geometry's record (``derive/derive.json``), the inputs it records that are under ``PATH``
    unchanged since; every other file listed by a sidecar. Snakemake's ``logs/`` and
    ``benchmarks/``, hidden files (a write's temporary file) and ``README.md`` are no
    artifacts and are passed over. Returns a one-line summary; :class:`ArtifactError` names
    the first file it cannot vouch for."""
    root = Path(path)
    if not root.exists():
        raise ArtifactError(f"{path}: no such file or folder: check the path (the results are "
                            "under results/)")
    files = [root] if root.is_file() else []
    for folder, dirs, names in os.walk(root):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".")
                         and d not in ("logs", "benchmarks"))
        files += [Path(folder) / n for n in sorted(names)
                  if not n.startswith(".") and n != "README.md"]
    sidecars = {f: doc for f in files if f.suffix == ".json" and (doc := sidecar_doc(f))}
    digests: dict[str, str] = {}        # a derive/ file is an input of every slice: hashed once

    def digest(f: Path) -> str:
        key = os.path.abspath(f)
        if key not in digests:
            digests[key] = sha256(f)
        return digests[key]
    vouched = set()
    for sc, doc in sidecars.items():
        _check_sidecar(sc, doc, root if root.is_dir() else root.parent, digest)
        vouched |= {os.path.abspath(f) for f in sidecar_files(sc, doc)}
    # a damaged sidecar first: it is why the files it listed are listed by none
    for f in sorted(files, key=lambda f: f.suffix != ".json"):
        if f in sidecars or os.path.abspath(f) in vouched:
            continue
        if f.suffix == ".json" and not listing_sidecars(f):
            read_sidecar(f)             # damaged JSON, or JSON that is no sidecar: said so
        sidecar_check(str(f), strict=True)   # listed by a sidecar outside PATH, or by none
    return (f"verified: {len(files)} artifact(s) under {path}, {len(sidecars)} sidecar(s): "
            "each listed by its sidecar with its checksum, the parameters those of its folder "
            "and geometry record (Snakemake's logs and benchmarks not checked)")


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
        check_parameters(p, doc)
        outputs, changed, missing = sidecar_state(p, doc)
        lines.append(f"  outputs: {len(outputs)} listed"
                     + (f"; changed since: {', '.join(_names(p, changed))}" if changed else "")
                     + (f"; missing: {', '.join(_names(p, missing))}" if missing else "")
                     + ("; all match their checksums" if outputs and not changed and not missing
                        else ""))
        return "\n".join(lines)
    if isinstance(doc, dict):
        return "\n".join([f"{path}: JSON document, {len(doc)} key(s)"]
                         + [f"  {k}: {json.dumps(v, sort_keys=True)[:150]}" for k, v in doc.items()])
    return f"{path}: JSON {type(doc).__name__}: {json.dumps(doc)[:150]}"


def _names(sc: Path, files: list[Path]) -> list[str]:
    """Files as paths relative to their sidecar's folder (``connect/connect_1_2_4.csv``)."""
    return [os.path.relpath(f, sc.parent) for f in files]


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

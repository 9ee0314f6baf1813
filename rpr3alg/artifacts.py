"""Artifacts: human-readable files written atomically, each with a JSON sidecar.

Every file is written to a temporary name in its directory and renamed into place, so a killed
job never leaves a partly written artifact that a later run would trust. Sidecars record the
stage, its parameters, the package versions and the checksums of inputs and outputs; they hold
no time stamps, so the same config gives byte-identical sidecars.
"""
from __future__ import annotations

import glob
import hashlib
import io
import json
import os
import platform
import tempfile
from importlib import metadata
from pathlib import Path
from typing import Iterable, Mapping

import flint

from .errors import ArtifactError
from .polys import VARIABLE_MEANING, degrees, from_text, to_text

# Sidecar fields that may differ between two runs of the same config (none at present; the
# benchmark files written by Snakemake hold the timings).
VOLATILE_FIELDS: tuple[str, ...] = ()


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8", "newline": "\n"})) as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        # a run killed while writing this artifact (SIGKILL: no cleanup) left its temporary
        # file; the job's rerun, which rewrote the artifact, removes it
        for stale in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
            stale.unlink(missing_ok=True)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_table(path: str | Path, frame) -> None:
    """A pandas DataFrame as CSV (exact values as text columns)."""
    buf = io.StringIO()
    frame.to_csv(buf, index=False, lineterminator="\n")
    write_atomic(path, buf.getvalue())


def poly_header(name: str, p: flint.fmpq_mpoly, description: str) -> str:
    names = p.context().names()
    lines = [f"# rpr3alg polynomial: {name}", f"# {description}",
             "# variables: " + ", ".join(f"{n} = {VARIABLE_MEANING.get(n, n)}" for n in names),
             "# degrees: " + ", ".join(f"{n} {d}" for n, d in degrees(p).items()),
             f"# terms: {len(p)}",
             "# exact rational coefficients, one term per line"]
    return "\n".join(lines) + "\n"


def write_poly(path: str | Path, name: str, p: flint.fmpq_mpoly, description: str) -> None:
    write_atomic(path, poly_header(name, p, description) + to_text(p) + "\n")


def read_poly(path: str | Path, ctx: flint.fmpq_mpoly_ctx) -> flint.fmpq_mpoly:
    return from_text(Path(path).read_text(encoding="utf-8"), ctx)


POLYS_SEPARATOR = "# --- polynomial"


def write_polys(path: str | Path, name: str, ps: Iterable[flint.fmpq_mpoly],
                description: str) -> None:
    """Several polynomials in one file, each with its own header after a separator line."""
    parts = [f"{POLYS_SEPARATOR} {k}\n" + poly_header(f"{name} [{k}]", q, description)
             + to_text(q) + "\n" for k, q in enumerate(ps, 1)]
    write_atomic(path, "".join(parts))


def read_polys(path: str | Path, ctx: flint.fmpq_mpoly_ctx) -> list[flint.fmpq_mpoly]:
    """Inverse of :func:`write_polys`."""
    parts: list[list[str]] = []
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        if line.startswith(POLYS_SEPARATOR):
            parts.append([])
        elif parts:
            parts[-1].append(line)
    return [from_text("\n".join(lines), ctx) for lines in parts]


def sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def versions() -> dict[str, str]:
    """Versions of the interpreter and of the packages that shape the results."""
    out = {"python": platform.python_version()}
    for pkg in ("rpr3alg", "sympy", "python-flint", "pandas"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    out["sympy_ground_types"] = os.environ.get("SYMPY_GROUND_TYPES", "")
    return out


def write_sidecar(path: str | Path, stage: str, parameters: Mapping, inputs: Iterable = (),
                  outputs: Iterable = (), summary: Mapping | None = None) -> None:
    """The JSON sidecar of a stage: what made its outputs and what they hold."""
    doc = {
        "stage": stage,
        "parameters": dict(parameters),
        "versions": versions(),
        "inputs": {str(p): sha256(p) for p in inputs},
        "outputs": {str(p): sha256(p) for p in outputs},
        "summary": dict(summary or {}),
        "volatile_fields": list(VOLATILE_FIELDS),
    }
    write_atomic(path, json.dumps(doc, indent=2, sort_keys=True) + "\n")


def read_sidecar(path: str | Path) -> dict:
    return json.loads(Path(path).read_text(encoding="utf-8"))


# --- inputs checked against the sidecars that made them --------------------------------------

def producing_sidecar(path: str | Path) -> tuple[Path, dict, str] | None:
    """The sidecar beside ``path`` that lists it among its outputs: ``(sidecar path, its
    document, the recorded sha256)``, or None. Sidecars live in their outputs' directory."""
    p = Path(path)
    for sc in sorted(p.parent.glob("*.json")):
        if sc.name == p.name:
            continue
        try:
            doc = json.loads(sc.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError):
            continue            # not a sidecar (or a damaged one, reported when it is read)
        if not isinstance(doc, dict) or "stage" not in doc or not isinstance(doc.get("outputs"), dict):
            continue
        for name, digest in doc["outputs"].items():
            if Path(name).name == p.name:
                return sc, doc, digest
    return None


def check_input(path: str | Path) -> Path:
    """Refuse an input artifact that is missing, has no sidecar, or differs from the checksum
    its sidecar recorded (changed or damaged after the stage that made it); a directory is
    checked file by file (every output its sidecars list). Returns ``Path(path)``.

    Raises :class:`ArtifactError` naming the file and what to do.
    """
    p = Path(path)
    if not p.exists():
        raise ArtifactError(f"input {p} is missing: run the workflow for the target that needs "
                            "it (Snakemake makes it), or rerun the stage that makes it")
    if p.is_dir():
        listed = [p / Path(name).name for sc in sorted(p.glob("*.json"))
                  for name in _sidecar_outputs(sc)]
        if not listed:
            raise ArtifactError(f"input directory {p} holds no sidecar listing its artifacts: "
                                "delete it and rerun the stage that makes it")
        for q in listed:
            check_input(q)
        return p
    found = producing_sidecar(p)
    if found is None:
        raise ArtifactError(f"input {p} has no sidecar (no JSON file beside it lists it among "
                            "its outputs): it was not made by a rpr3alg stage, or its sidecar "
                            f"was deleted. Delete {p} and rerun the workflow (Snakemake remakes "
                            "it)")
    sc, doc, digest = found
    if sha256(p) != digest:
        raise ArtifactError(
            f"input {p} does not match its sidecar {sc} (stage {doc['stage']}): it was changed "
            f"or damaged after it was made, and is not used. Delete {p} and rerun the workflow "
            f"(Snakemake remakes it), or rerun its stage with --forcerun {doc['stage']}")
    return p


def _sidecar_outputs(sc: Path) -> list[str]:
    try:
        doc = json.loads(sc.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return []
    if not isinstance(doc, dict) or "stage" not in doc or not isinstance(doc.get("outputs"), dict):
        return []
    return list(doc["outputs"])


def check_inputs(paths: Iterable[str | Path]) -> list[Path]:
    """:func:`check_input` on each path."""
    return [check_input(p) for p in paths]

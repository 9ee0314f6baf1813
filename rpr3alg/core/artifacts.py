"""Artifacts: human-readable files written atomically, each with a JSON sidecar.

Every file is written to a temporary name in its directory and renamed into place, so a killed
job never leaves a partly written artifact that a later run would trust. Sidecars record the
stage, its parameters, the package versions and the checksums of inputs and outputs; they hold
no time stamps, so the same config gives byte-identical sidecars.
"""
from __future__ import annotations

import csv
import errno
import functools
import glob
import hashlib
import io
import json
import os
import platform
import re
import threading
from collections.abc import Iterable, Mapping
from pathlib import Path

import flint

from .errors import ArtifactError, WriteError
from .polys import VARIABLE_MEANING, degrees, to_text

# Sidecar fields that may differ between two runs of the same config (none at present; the
# benchmark files written by Snakemake hold the timings).
VOLATILE_FIELDS: tuple[str, ...] = ()


_PROC_STATUS = "/proc/self/status"
_umask_lock = threading.Lock()
_umask_cached: int | None = None


def current_umask() -> int:
    """The process's umask, read without changing it: from the ``Umask:`` line of
    ``/proc/self/status`` (Linux 4.7 and later); elsewhere read once by setting and restoring it
    (under a lock, so two threads of this module never race) and remembered."""
    global _umask_cached
    try:
        with open(_PROC_STATUS, encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    with _umask_lock:
        if _umask_cached is None:
            old = os.umask(0o077)
            os.umask(old)
            _umask_cached = old
        return _umask_cached


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename.

    The file gets the mode ``open()`` would give it (``0o666`` less the umask), not the
    ``0o600`` of the temporary file, so results on a shared file system are readable by the
    group or everyone as the user's umask says."""
    path = Path(path)
    mode = "wb" if isinstance(data, bytes) else "w"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = _temporary_file(path)
    except OSError as exc:
        raise write_error(exc, path) from None
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8", "newline": "\n"})) as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        # a run killed while writing this artifact (SIGKILL: no cleanup) left its temporary
        # file; the job's rerun, which rewrote the artifact, removes it
        for stale in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
            stale.unlink(missing_ok=True)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            # a full disk, a file-size limit (the process ignores SIGXFSZ, so write() fails
            # with EFBIG), a read-only folder: one line naming the file, not a traceback
            raise write_error(exc, path) from None
        raise


# why a write failed and what to change, by errno
_WRITE_CAUSES = {
    errno.ENOSPC: ("no space left on device", "free space and rerun"),
    errno.EDQUOT: ("disk quota exceeded", "free space within the quota and rerun"),
    errno.EFBIG: ("file too large", "the file-size limit of this process (ulimit -f) is below "
                  "the file's size: raise it and rerun"),
    errno.EROFS: ("read-only file system", "run from a writable copy (or working directory)"),
    errno.EACCES: ("permission denied", "make its folder writable and rerun"),
    errno.EPERM: ("operation not permitted", "make its folder writable and rerun"),
}


def write_error(exc: OSError, path: str | Path) -> WriteError:
    """The :class:`WriteError` of an ``OSError`` met writing ``path``: one line with the file,
    the cause and what to change (``no space left on device writing results/.../Q.poly: free
    space and rerun``)."""
    cause, advice = _WRITE_CAUSES.get(exc.errno, (exc.strerror or str(exc) or type(exc).__name__,
                                                  "check its folder and rerun"))
    return WriteError(f"{cause} writing {path}: {advice}")


def _temporary_file(path: Path) -> tuple[int, str]:
    """A new file ``.NAME.XXXXXXXX.tmp`` beside ``path``, opened for writing with mode
    ``0o600``: ``tempfile.mkstemp``'s contract, without importing ``tempfile`` (with ``shutil``
    and ``random`` a few ms of every job's start)."""
    flags = os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        tmp = os.path.join(path.parent, f".{path.name}.{os.urandom(6).hex()}.tmp")
        try:
            return os.open(tmp, flags, 0o600), tmp
        except FileExistsError:
            continue
    raise FileExistsError(f"no unused temporary file name beside {path}")


def write_table(path: str | Path, frame, columns: list[str] | None = None) -> None:
    """A table as CSV (exact values as text columns): a pandas DataFrame, or rows (dicts, a
    missing key an empty cell) with their ``columns``, written by the standard library's
    ``csv`` to the same bytes as pandas' ``to_csv`` would (the small stages import no pandas:
    it was most of a 0.5 s job).

    >>> import tempfile, os
    >>> out = os.path.join(tempfile.mkdtemp(), "t.csv")
    >>> write_table(out, [{"root": 1, "t": "[0.5 +/- 1e-90]"}, {"root": 2}], ["root", "t"])
    >>> print(open(out).read(), end="")
    root,t
    1,[0.5 +/- 1e-90]
    2,
    """
    buf = io.StringIO()
    if columns is None:
        frame.to_csv(buf, index=False, lineterminator="\n")
    else:
        # pandas' writer is this csv writer: minimal quoting, "\n"; None and NaN are empty
        out = csv.writer(buf, lineterminator="\n")
        out.writerow(columns)
        out.writerows([_cell(row.get(c)) for c in columns] for row in frame)
    write_atomic(path, buf.getvalue())


def _cell(value) -> str:
    """A value as pandas writes it to CSV (floats by ``repr``, None and NaN empty)."""
    if value is None or (isinstance(value, float) and value != value):
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def read_table(path: str | Path) -> list[dict[str, str]]:
    """The rows of a CSV table as dicts of text (as ``pandas.read_csv(path, dtype=str,
    keep_default_na=False)`` reads them, without pandas)."""
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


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


RERUN = "delete it and rerun the stage that made it"
_TERMS = re.compile(r"#\s*terms:\s*(\S*)\s*$")
_VARIABLES = re.compile(r"#\s*variables:\s*(.*)$")


def read_text_artifact(path: str | Path) -> str:
    """The UTF-8 text of an artifact, or an :class:`ArtifactError` naming the file."""
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise ArtifactError(f"{path}: no such file: check the path, or rerun the stage that "
                            "makes it") from None
    except IsADirectoryError:
        raise ArtifactError(f"{path}: is a directory, not an artifact") from None
    except OSError as exc:
        raise ArtifactError(f"{path}: cannot be read ({exc.strerror})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ArtifactError(f"{path}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                            f"{exc.start}), so not an artifact rpr3alg wrote: {RERUN}") from None


def header_variables(text: str) -> tuple[str, ...] | None:
    """The variable names of a polynomial file's ``# variables:`` header line (the first one)."""
    for line in text.splitlines():
        m = _VARIABLES.match(line.strip())
        if m:
            return tuple(re.findall(r"(?:^|,\s*)(\w+)\s*=", m.group(1)))
    return None


def _parse_terms(path: str | Path, lines: list[tuple[int, str]],
                 ctx: flint.fmpq_mpoly_ctx) -> flint.fmpq_mpoly:
    """One polynomial from its numbered lines (header and terms): the header's term count is
    checked against the term lines and the parsed polynomial, a line that does not parse is
    named."""
    declared = None
    terms: list[tuple[int, str]] = []
    headers: list[str] = []
    for no, line in lines:
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            headers.append(s)
            m = _TERMS.match(s)
            if m:
                if not m.group(1).isdigit():
                    raise ArtifactError(f"{path}, line {no}: the header's term count "
                                        f"{m.group(1)!r} is not a number: {RERUN}")
                declared = int(m.group(1))
            continue
        terms.append((no, s))
    variables = header_variables("\n".join(headers))     # header lines only: a 5000-term file
    if declared is None:
        raise ArtifactError(f"{path}: no '# terms: N' header line, so it cannot be checked "
                            f"whole (not a polynomial rpr3alg wrote, or a damaged header): {RERUN}")
    if variables is not None and variables != tuple(ctx.names()):
        raise ArtifactError(f"{path}: a polynomial in ({', '.join(variables)}), not in "
                            f"({', '.join(ctx.names())}): is it the right file? If so, {RERUN}")
    found = 0 if len(terms) == 1 and terms[0][1] == "0" else len(terms)
    if found != declared:
        raise ArtifactError(f"{path}: truncated or damaged: its header says {declared} term(s) "
                            f"but it holds {found} term line(s): {RERUN}")
    body = " ".join(s for _, s in terms).lstrip("+")
    try:
        p = flint.fmpq_mpoly(body or "0", ctx)
    except ValueError:
        for no, s in terms:
            try:
                flint.fmpq_mpoly(s.lstrip("+") or "?", ctx)
            except ValueError:
                raise ArtifactError(f"{path}, line {no}: not a term of a polynomial in "
                                    f"{', '.join(ctx.names())}: {s[:60]!r}: {RERUN}") from None
        raise ArtifactError(f"{path}: the terms do not make a polynomial: {RERUN}") from None
    if len(p) != declared:
        raise ArtifactError(f"{path}: damaged: its {found} term lines make {len(p)} distinct "
                            f"term(s), its header says {declared}: {RERUN}")
    return p


def _check_ends_with_newline(path: str | Path, text: str) -> None:
    if text and not text.endswith("\n"):
        raise ArtifactError(f"{path}: truncated: its last line is cut short (no final newline): "
                            f"{RERUN}")


def read_poly(path: str | Path, ctx: flint.fmpq_mpoly_ctx) -> flint.fmpq_mpoly:
    """Inverse of :func:`write_poly`; an :class:`ArtifactError` names a truncated or damaged
    file (the header's term count is checked, and every line must parse)."""
    text = read_text_artifact(path)
    if not text.strip():
        raise ArtifactError(f"{path}: empty file, not a polynomial: {RERUN}")
    _check_ends_with_newline(path, text)
    return _parse_terms(path, list(enumerate(text.splitlines(), 1)), ctx)


POLYS_SEPARATOR = "# --- polynomial"
POLYS_COUNT = "# rpr3alg polynomials:"


def write_polys(path: str | Path, name: str, ps: Iterable[flint.fmpq_mpoly],
                description: str) -> None:
    """Several polynomials in one file: a first line with their number, then each with its own
    header after a separator line."""
    ps = list(ps)
    parts = [f"{POLYS_SEPARATOR} {k}\n" + poly_header(f"{name} [{k}]", q, description)
             + to_text(q) + "\n" for k, q in enumerate(ps, 1)]
    write_atomic(path, f"{POLYS_COUNT} {len(ps)} ({name})\n" + "".join(parts))


def read_polys(path: str | Path, ctx: flint.fmpq_mpoly_ctx) -> list[flint.fmpq_mpoly]:
    """Inverse of :func:`write_polys`; the number of polynomials and each one's term count are
    checked (:class:`ArtifactError` naming the file and line)."""
    text = read_text_artifact(path)
    lines = text.splitlines()
    m = re.match(re.escape(POLYS_COUNT) + r"\s*(\d+)\b", lines[0]) if lines else None
    if m is None:
        raise ArtifactError(f"{path}: no '{POLYS_COUNT} N' first line, so it cannot be checked "
                            f"whole (empty, or not a file of polynomials rpr3alg wrote): {RERUN}")
    _check_ends_with_newline(path, text)
    parts: list[list[tuple[int, str]]] = []
    for no, line in enumerate(lines[1:], 2):
        if line.startswith(POLYS_SEPARATOR):
            parts.append([])
        elif parts:
            parts[-1].append((no, line))
        elif line.strip():
            raise ArtifactError(f"{path}, line {no}: text before the first "
                                f"'{POLYS_SEPARATOR}' line: {RERUN}")
    if len(parts) != int(m.group(1)):
        raise ArtifactError(f"{path}: truncated or damaged: its first line says {m.group(1)} "
                            f"polynomial(s) but it holds {len(parts)}: {RERUN}")
    return [_parse_terms(path, part, ctx) for part in parts]


def sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


_version_reader = None       # a quicker reader of installed versions (workflow.startup)


def use_version_reader(reader) -> None:
    """Read installed versions with ``reader(pkg)`` (a version, or None to ask
    ``importlib.metadata``): the stage commands install a quicker one
    (:func:`rpr3alg.workflow.startup.installed_version`)."""
    global _version_reader
    _version_reader = reader
    _package_versions.cache_clear()


def versions() -> dict[str, str]:
    """Versions of the interpreter and of the packages that shape the results."""
    return {"python": platform.python_version(), **_package_versions(),
            "sympy_ground_types": os.environ.get("SYMPY_GROUND_TYPES", "")}


@functools.lru_cache(maxsize=None)      # the installed packages do not change under a process
def _package_versions() -> dict[str, str]:
    out = {}
    for pkg in ("rpr3alg", "sympy", "python-flint", "pandas"):
        version = None if _version_reader is None else _version_reader(pkg)
        if version is None:
            from importlib import metadata
            try:
                version = metadata.version(pkg)
            except metadata.PackageNotFoundError:
                version = "not installed"
        out[pkg] = version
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


def read_json(path: str | Path):
    """A JSON artifact, or an :class:`ArtifactError` naming the file, line and column."""
    text = read_text_artifact(path)
    if not text.strip():
        raise ArtifactError(f"{path}: empty file, not JSON: {RERUN}")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ArtifactError(f"{path}: not valid JSON (line {exc.lineno}, column {exc.colno}: "
                            f"{exc.msg}): {RERUN}") from None


def read_sidecar(path: str | Path) -> dict:
    doc = read_json(path)
    if not isinstance(doc, dict) or "stage" not in doc:
        raise ArtifactError(f"{path}: JSON but not a sidecar (no 'stage' field): {RERUN}")
    return doc


# --- inputs checked against the sidecars that made them --------------------------------------

SLICE_FOLDER = "rho1_"      # a slice's folder: rho1_{rho1} (the registry's SLICE pattern)
# what a sidecar and the job that reads its files (or the folder they lie in) must agree on:
# the geometry (its exact values, and the h2 they give), the slice and the route
COMPARED = ("geometry", "h2", "rho1", "method")


def sidecar_doc(sc: str | Path) -> dict | None:
    """The document of a sidecar, or None for a JSON file that is not one (or is damaged)."""
    try:
        doc = json.loads(Path(sc).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(doc, dict) or "stage" not in doc or not isinstance(doc.get("outputs"), dict):
        return None
    return doc


def written_in(doc: Mapping) -> str | None:
    """The folder a sidecar was written in, as its stage recorded it: the folder of its outputs
    nearest the top (a stage writes its sidecar beside its outputs, some of them in a subfolder
    such as ``connect/``). None for a sidecar that lists no output."""
    outs = doc.get("outputs")
    if not isinstance(outs, dict) or not outs:
        return None
    return min((os.path.dirname(k) for k in outs), key=lambda d: (_depth(d), d))


@functools.lru_cache(maxsize=4096)
def _depth(folder: str) -> int:
    """How many parts ``folder`` has (asked for every output of every sidecar a check reads)."""
    return len(Path(folder).parts)


def sidecar_files(sc: str | Path, doc: Mapping, field: str = "outputs") -> dict[Path, str]:
    """The files a sidecar lists under ``field`` (``outputs`` or ``inputs``) with the sha256 it
    recorded, as paths where they are now. A stage records the paths it was given (relative to
    its working directory, or absolute); each is read relative to the folder the sidecar was
    written in (:func:`written_in`), so that the motions in ``connect/``, the inputs in
    ``../derive/`` and a results folder copied elsewhere are found as they were written."""
    made_in, files = written_in(doc), doc.get(field)
    if made_in is None or not isinstance(files, dict):
        return {}
    here = Path(sc).parent
    return {Path(os.path.normpath(here / os.path.relpath(k, made_in or "."))): v
            for k, v in files.items()}


def listing_sidecars(path: str | Path) -> list[tuple[Path, dict, str]]:
    """The sidecars that list ``path`` among their outputs: ``(sidecar path, its document, the
    recorded sha256)`` each. Sidecars live in their outputs' folder, or the one above for the
    outputs a stage writes in a subfolder (the motions of ``connect/``); a JSON file that is
    not a sidecar, or a damaged one, is passed over here (it is reported when it is read
    itself)."""
    p = Path(path)
    want = os.path.abspath(p)
    seen: set[str] = set()
    for folder in (p.parent, Path(os.path.normpath(p.parent / ".."))):
        where = os.path.abspath(folder)
        if where in seen:
            continue
        seen.add(where)
        try:        # plain strings: this runs for every input of every job (and API call)
            names = sorted(n for n in os.listdir(where) if n.endswith(".json"))
        except OSError:
            continue
        found = []
        for name in names:
            sc = os.path.join(where, name)
            if sc == want:
                continue
            try:
                with open(sc, "rb") as f:
                    doc, listed = _listed_outputs(sc, f.read())
            except OSError:
                continue
            if want in listed:
                found.append((folder / name, doc, listed[want]))
        if found:
            return found
    return []


@functools.lru_cache(maxsize=256)
def _listed_outputs(sc: str, data: bytes) -> tuple[dict | None, dict[str, str]]:
    """A sidecar's document (None if it is not one) and its outputs by absolute path, parsed
    once per content: keyed by the file's bytes, so that a changed sidecar is read again (the
    checks of one call read the same sidecars many times)."""
    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None, {}
    if not isinstance(doc, dict) or "stage" not in doc or not isinstance(doc.get("outputs"), dict):
        return None, {}
    return doc, {os.path.abspath(f): d for f, d in sidecar_files(sc, doc).items()}


def slice_of(folder: str | Path | None) -> str | None:
    """The ``rho1`` text of a slice's folder (``rho1_14.98``: ``14.98``), else None."""
    name = Path(folder).name if folder else ""
    if name.startswith(SLICE_FOLDER) and len(name) > len(SLICE_FOLDER):
        return name[len(SLICE_FOLDER):]
    return None


def recorded_parameters(doc: Mapping) -> dict:
    """The parameters of :data:`COMPARED` a sidecar records; for a sidecar that records no
    ``rho1`` (``factors.json``, ``roots.json``), the slice of the folder it was written in."""
    params = doc.get("parameters") if isinstance(doc.get("parameters"), dict) else {}
    out = {k: params[k] for k in COMPARED if k in params and not isinstance(params[k], list)}
    if "rho1" not in out and slice_of(written_in(doc)):
        out["rho1"] = slice_of(written_in(doc))
    return out


def job_parameters(values: Mapping[str, object]) -> dict:
    """A job's parameters as sidecars record them, for :func:`check_input`: ``geometry`` as its
    exact text (with its ``h2``), ``rho1`` as its canonical decimal, ``method``; the others
    (and a list of ``rho1``) are left out."""
    from .exact import canonical_decimal
    out: dict = {}
    g = values.get("geometry")
    if hasattr(g, "as_text"):
        out["geometry"], out["h2"] = g.as_text(), str(g.h2)
    if "rho1" in values and not isinstance(values["rho1"], (list, tuple)):
        from fractions import Fraction
        r = values["rho1"]
        out["rho1"] = canonical_decimal(r) if isinstance(r, Fraction) else str(r)
    if isinstance(values.get("method"), str):
        out["method"] = values["method"]
    return out


def _shown(value: object) -> str:
    """A recorded exact value as a user writes it: ``749/50`` as ``14.98``."""
    from fractions import Fraction

    from .exact import canonical_decimal
    try:
        return canonical_decimal(Fraction(str(value)))
    except (ValueError, ZeroDivisionError):
        return str(value)


def parameter_differences(recorded: Mapping, expected: Mapping) -> list[tuple[str, str]]:
    """The parameters of :data:`COMPARED` that both record, with different values: ``(as
    recorded, as expected)`` text pairs (``("rho1 = 17", "rho1 = 14.98")``; a geometry by its
    differing values, ``("d1 = 17.04", "d1 = 17.05")``)."""
    out = []
    for k in COMPARED:
        if k not in recorded or k not in expected or recorded[k] == expected[k]:
            continue
        a, b = recorded[k], expected[k]
        if k == "geometry" and isinstance(a, dict) and isinstance(b, dict):
            keys = [x for x in sorted({*a, *b}) if a.get(x) != b.get(x)]
            out.append((", ".join(f"{x} = {_shown(a.get(x))}" for x in keys),
                        ", ".join(f"{x} = {_shown(b.get(x))}" for x in keys)))
        elif k == "h2" and out and "geometry" in recorded and "geometry" in expected:
            continue                                # said by the geometry's values
        else:
            out.append((f"{k} = {_shown(a)}", f"{k} = {_shown(b)}"))
    return out


def check_input(path: str | Path, parameters: Mapping | None = None) -> Path:
    """Refuse an input artifact that is missing, has no sidecar, differs from the checksum its
    sidecar recorded (changed or damaged after the stage that made it), or was made for another
    job: its sidecar records another ``rho1``, route or geometry than ``parameters`` (the job's,
    as :func:`job_parameters` gives them), or was written in another slice's folder than the
    one it lies in (copied or moved there). A directory is checked file by file (every output
    its sidecars list in it). Returns ``Path(path)``.

    Raises :class:`ArtifactError` naming the file, the parameter and what to do.
    """
    p = Path(path)
    if not p.exists():
        raise ArtifactError(f"input {p} is missing: run the workflow for the target that needs "
                            "it (Snakemake makes it), or rerun the stage that makes it")
    if p.is_dir():
        inside = os.path.abspath(p) + os.sep
        listed = sorted({f for folder in (p, p.parent) for sc in sorted(folder.glob("*.json"))
                         for f in sidecar_files(sc, sidecar_doc(sc) or {})
                         if os.path.abspath(f).startswith(inside)})
        if not listed:
            raise ArtifactError(f"input directory {p} holds no artifact a sidecar lists: "
                                "delete it and rerun the stage that makes it")
        for q in listed:
            check_input(q, parameters)
        return p
    found = listing_sidecars(p)
    if not found:
        raise ArtifactError(f"input {p} has no sidecar (no JSON file beside it lists it among "
                            "its outputs): it was not made by a rpr3alg stage, or its sidecar "
                            f"was deleted. Delete {p} and rerun the workflow (Snakemake remakes "
                            "it)")
    digest = sha256(p)
    for sc, doc, want in found:
        if digest != want:
            raise ArtifactError(
                f"input {p} does not match its sidecar {sc} (stage {doc['stage']}): it was "
                f"changed or damaged after it was made, and is not used. Delete {p} and rerun "
                f"the workflow (Snakemake remakes it), or rerun its stage with --forcerun "
                f"{doc['stage']}")
    for sc, doc, _ in found:
        # the job's own parameters, else the slice of the folder the sidecar lies in
        expected = {**({"rho1": slice_of(sc.parent)} if slice_of(sc.parent) else {}),
                    **(parameters or {})}
        diffs = parameter_differences(recorded_parameters(doc), expected)
        if diffs:
            raise ArtifactError(
                f"input {p} was made for another job: its sidecar {sc} (stage {doc['stage']}) "
                f"records {'; '.join(f'{a} where this job has {b}' for a, b in diffs)}. It "
                "was copied or moved from another slice, route or geometry, and is not used. "
                f"Delete {p} and rerun the workflow (Snakemake remakes it), or rerun its stage "
                f"with --forcerun {doc['stage']}")
    return p


def check_inputs(paths: Iterable[str | Path], parameters: Mapping | None = None) -> list[Path]:
    """:func:`check_input` on each path."""
    return [check_input(p, parameters) for p in paths]

"""Which source files a stage depends on, and their hash.

Snakemake reruns a job when its params change, not when a module it imports changes; the rules
therefore carry, as a param, the hash of the stage module and of every ``rpr3alg`` module it
imports (found by reading the import statements), so that a change of the code reruns exactly
the stages it affects.

>>> "steps/derive.py" in stage_sources("steps.derive")
True
>>> "steps/cusps.py" in stage_sources("steps.derive")
False
"""
from __future__ import annotations

import compileall
import hashlib
import re
import shutil
from functools import lru_cache
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parents[1]
CHECKOUT = PACKAGE_DIR.parent                   # a source checkout: the workflow's folder
WORKFLOW_FILES = ("Snakefile", "rules", "config", "envs", "profiles", PACKAGE_DIR.name)


def copy_workflow(dest: str | Path) -> Path:
    """The files a run of the workflow needs (the Snakefile, its rules, config, environment and
    profiles, and the package), copied from the source checkout into the folder ``dest`` (made
    if missing), without ``__pycache__``: a fresh working directory, for tests and benchmarks."""
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES:
        src = CHECKOUT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(src, dest / name)
    return dest


def compile_package() -> bool:
    """Write the bytecode of every module of the package (``__pycache__``, as an installation
    does), once, before the jobs start: each job is a new process importing the package, and
    where Python writes no bytecode (``PYTHONDONTWRITEBYTECODE``, usual in containers) each
    would compile twenty-odd modules again, 15-45 ms a job. Modules already compiled are only
    checked (their time stamps). False when a file could not be written (a read-only install):
    the jobs then compile as before."""
    try:
        return bool(compileall.compile_dir(PACKAGE_DIR, quiet=2))
    except OSError:
        return False


def _file(parts: list[str]) -> Path | None:
    """The source file of the package module ``parts`` (a module or a package's __init__)."""
    base = PACKAGE_DIR.joinpath(*parts)
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    return None


def _name(path: Path) -> str:
    """``steps.derive`` for ``rpr3alg/steps/derive.py``, ``steps`` for its ``__init__.py``."""
    parts = list(path.relative_to(PACKAGE_DIR).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts) or "__init__"


# import statements at the start of a line (in functions too), across lines in parentheses
# ``from X import (a,\n b)`` or after a backslash. Read with two patterns rather than parsed (ast.parse of the package was 0.18 s of every
# Snakemake start): a docstring line that reads like an import can only add a file to a hash
# (a rerun too many), never drop one; a test checks them against the parser on the package.
_FROM = re.compile(r"^[ \t]*from[ \t]+(\.+[\w.]*|rpr3alg(?:\.[\w.]+)?)[ \t]+import[ \t]+"
                   r"(\([^)]*\)|(?:[^\n]*\\\n)*[^\n]*)", re.M)
_IMPORT = re.compile(r"^[ \t]*import[ \t]+((?:[^\n]*\\\n)*[^\n]*)", re.M)


def _names(text: str) -> list[str]:
    """The imported names of ``a as b, c`` or ``(a,\n b,  # comment\n)``."""
    text = re.sub(r"#[^\n]*", "", text).strip().strip("()")
    return [n.split()[0] for n in text.replace("\\\n", " ").split(",") if n.strip()]


@lru_cache(maxsize=None)
def _imports(module: str) -> frozenset[str]:
    """Dotted names of the package modules imported by ``module`` (relative or absolute
    imports, in functions too), with the packages they sit in."""
    path = _file(module.split(".")) if module != "__init__" else PACKAGE_DIR / "__init__.py"
    source = path.read_text(encoding="utf-8")
    here = module.split(".")[:-1] if path.name != "__init__.py" else module.split(".")
    found: set[Path] = set()
    targets: list[list[str]] = []
    for m in _FROM.finditer(source):
        origin = m.group(1)
        level = len(origin) - len(origin.lstrip("."))
        if level:
            base = here[:len(here) - level + 1] if level > 1 else list(here)
            mod = [p for p in origin[level:].split(".") if p]
        else:
            base, mod = [], origin.split(".")[1:]           # drop "rpr3alg"
        targets.append(base + mod)
        targets += [base + mod + [n] for n in _names(m.group(2))]
    for m in _IMPORT.finditer(source):
        targets += [n.split(".")[1:] for n in _names(m.group(1)) if n.startswith("rpr3alg.")]
    for t in targets:
        for k in range(1, len(t) + 1):                      # the module and the packages above
            f = _file(t[:k])
            if f is not None:
                found.add(f)
    return frozenset(_name(f) for f in found) - {module}


def stage_sources(module: str) -> list[str]:
    """Files (relative to the package) of ``module`` (dotted, e.g. ``steps.derive``) and of
    everything of the package it imports, transitively, ``__init__`` files included."""
    seen, todo = set(), [module, "__init__"]
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo.extend(_imports(m))
        parts = m.split(".")
        todo.extend(".".join(parts[:k]) for k in range(1, len(parts)))
    files = {(PACKAGE_DIR / "__init__.py") if m == "__init__" else _file(m.split("."))
             for m in seen}
    return sorted(str(f.relative_to(PACKAGE_DIR)) for f in files if f is not None)


def source_hash(module: str) -> str:
    """SHA-256 over the sources of :func:`stage_sources` (names and contents)."""
    h = hashlib.sha256()
    for name in stage_sources(module):
        h.update(name.encode())
        h.update(b"\0")
        h.update((PACKAGE_DIR / name).read_bytes())
    return h.hexdigest()[:16]

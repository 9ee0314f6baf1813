"""Which source files a stage depends on, and their hash.

Snakemake reruns a job when its params change, not when a module it imports changes; the rules
therefore carry, as a param, the hash of the stage module and of every ``rpr3alg`` module it
imports (found by reading the import statements), so that a change of the code reruns exactly
the stages it affects.

>>> "derive.py" in stage_sources("derive")
True
>>> "cusps.py" in stage_sources("derive")
False
"""
from __future__ import annotations

import ast
import hashlib
from functools import lru_cache
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


@lru_cache(maxsize=None)
def _imports(module: str) -> frozenset[str]:
    """Names of the package modules imported by ``module`` (relative or absolute imports)."""
    tree = ast.parse((PACKAGE_DIR / f"{module}.py").read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 and node.module:
                out.add(node.module.split(".")[0])
            elif node.level == 1:
                out.update(a.name for a in node.names)
            elif node.module and node.module.startswith("rpr3alg."):
                out.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("rpr3alg."):
                    out.add(a.name.split(".")[1])
    return frozenset(m for m in out if (PACKAGE_DIR / f"{m}.py").exists())


def stage_sources(module: str) -> list[str]:
    """File names of ``module`` and everything of the package it imports, transitively."""
    seen, todo = set(), [module, "__init__"]
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo.extend(_imports(m))
    return sorted(f"{m}.py" for m in seen)


def source_hash(module: str) -> str:
    """SHA-256 over the sources of :func:`stage_sources` (names and contents)."""
    h = hashlib.sha256()
    for name in stage_sources(module):
        h.update(name.encode())
        h.update(b"\0")
        h.update((PACKAGE_DIR / name).read_bytes())
    return h.hexdigest()[:16]

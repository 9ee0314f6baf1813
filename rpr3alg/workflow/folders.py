"""A results folder belongs to one geometry, and a run must be able to write its folders.

The derive stage records its geometry in ``results/NAME/derive/derive.json``; a config (or a
notebook ``Manipulator``) whose geometry ``NAME`` differs from that record is refused before
any job, so that the results of two geometries never share a folder.
"""
from __future__ import annotations

import json
import os
from fractions import Fraction
from pathlib import Path

from ..core.errors import ConfigError, WriteError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from .stages import DERIVE_RECORD, RESULTS, SLICE_FOLDER_PREFIX, SWEEP_FOLDER


def check_results_geometries(st, results: str | Path = RESULTS) -> None:
    """Refuse a config (its :class:`~rpr3alg.workflow.config.Settings` ``st``) whose geometry
    ``NAME`` differs from the one that made ``results/NAME/`` (:func:`check_results_folder`,
    for each geometry of the config)."""
    for name, g in st.geometries.items():
        check_results_folder(g, results, f"geometries.{name}", st.raw_geometries[name])


def check_results_folder(g: Geometry, results: str | Path = RESULTS, key: str | None = None,
                         value: object = None) -> None:
    """Refuse to put the results of ``g`` in ``results/NAME/`` (``NAME``: its name) when the
    geometry that made that folder differs (recorded by the derive stage in
    ``results/NAME/derive/derive.json``): results of two geometries must never share a folder.
    A folder with slice or sweep results but no such record is refused too (its geometry cannot
    be told). The workflow checks every geometry of its config so before any job, the notebook
    API before every stage it runs; ``key`` and ``value`` are what the message names (the
    config's ``geometries.NAME`` and its entry by default)."""
    name = g.name
    key = f"geometries.{name}" if key is None else key
    value = g.as_text() if value is None else value
    folder = Path(results) / name
    record = folder / DERIVE_RECORD
    if record.exists():
        try:
            made = json.loads(record.read_text(encoding="utf-8"))["parameters"]["geometry"]
        except (OSError, ValueError, KeyError, TypeError):
            raise ConfigError(key, value, f"cannot be compared with the results in {folder}: "
                              f"its record {record} is damaged; delete {folder} (or move it "
                              "away)") from None
        now = g.as_text()
        if made != now:
            diff = ", ".join(f"{k} = {_decimal_text(made.get(k))} there, "
                             f"{_decimal_text(now[k])} here" for k in now if made.get(k) != now[k])
            raise ConfigError(key, value, f"differs from the geometry that made {folder} "
                              f"({diff}); results must not mix geometries: give this geometry "
                              f"another name, or delete {folder} (or move it away) to recompute")
    elif folder.is_dir() and any(any(d.glob("*.json")) for d in folder.iterdir()
                                 if d.is_dir() and (d.name.startswith(SLICE_FOLDER_PREFIX)
                                                    or d.name == SWEEP_FOLDER)):
        raise ConfigError(key, value, f"cannot be matched with the results in {folder}: they "
                          f"have no record of their geometry ({record} is missing); delete "
                          f"{folder} (or move it away) so that nothing of another geometry is "
                          "mixed in")


def _decimal_text(fraction_text: object) -> str:
    """``p/q`` text of a sidecar as the decimal a user wrote (or as it is)."""
    try:
        return canonical_decimal(Fraction(str(fraction_text)))
    except (ValueError, ZeroDivisionError):
        return str(fraction_text)


def check_writable(workdir: str | Path = ".") -> None:
    """Refuse a working directory a run cannot write: Snakemake keeps its records in
    ``.snakemake/`` there, and the results go to ``results/`` (each made if missing). A
    :class:`WriteError` naming the folder, why and what to do (Snakemake's own message is a
    traceback of a ``PermissionError``)."""
    base = Path(workdir)
    for name, what in ((".snakemake", "Snakemake's records"), (RESULTS, "the results")):
        folder = base / name if (base / name).exists() else base
        if not os.access(folder, os.W_OK | os.X_OK):
            try:
                read_only = bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
            except OSError:
                read_only = False
            raise WriteError(f"{os.path.abspath(folder)}: cannot be written "
                             f"({'a read-only file system' if read_only else 'permission denied'})"
                             f", and a run writes {what} in {os.path.abspath(base / name)}: run "
                             "the workflow from a writable copy of it (or make the folder "
                             "writable)")

"""A notebook-first API on top of the stages: the same ``run()`` of every stage, called in
order into a results folder (a temporary one by default), so that every table and figure is the
workflow's own artifact, with no Snakemake and no second implementation.

>>> m = Manipulator.from_text("paper", A2x="15.91", A3x="0", A3y="10", d1="17.04",
...                           d2="16.54", d3="20.84")
>>> m
Manipulator('paper', A2x=15.91, A3x=0, A3y=10, d1=17.04, d2=16.54, d3=20.84)
>>> s = m.slice("14.98", route="kernel", digits=40)
>>> len(s.cusps), s.complete
(6, 'proved')
>>> s
Slice(paper, rho1 = 14.98, kernel route, 40 digits: 6 cusps, complete by proof)

Arguments are checked as the config checks them, by the same functions (exact numbers of
every exact Python type, positive lengths, ranges, names that are folder names, a platform
that closes, ...), before any work; errors name the argument and the call
(``argument d1 of Manipulator.from_text(...) = '-1' must be a positive length``). The results
folder is guarded as the workflow guards its own: it belongs to one geometry
(:func:`check_results_folder`, on every call), and every file a stage reads, or the API returns,
is checked against its sidecar as the stage commands check theirs (:func:`check_stage_inputs`).

A ``workdir`` remembers: a stage is not run again when its sidecar vouches for the files on disk
(:func:`vouched`: made by the same parameters and versions from the same input files), so a new
kernel on the same ``workdir`` (or a results folder the workflow made) reads what is there. A
file that does not match its own sidecar is refused with an :class:`ArtifactError` (delete it
and the API makes it again); files made for other parameters are made again.

Tables are pandas DataFrames read from the artifacts: numbers as floats, the exact text kept in
``*_text`` columns; the wide ones (:class:`Table`) show the columns a person reads and keep the
others. ``plot()`` and ``plot_cspace()`` return matplotlib figures drawn by the figures stage's
own functions (closed in pyplot, so that a notebook shows each once). Stages that run show a
progress bar (tqdm) instead of their log lines, which are kept in ``m.log``.
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import os
import re
import sys
import tempfile
import threading
import warnings
from fractions import Fraction
from pathlib import Path
from typing import Callable, Iterator

import pandas as pd

from .core.artifacts import (check_input, job_parameters, read_poly, read_sidecar, sha256,
                             sidecar_files, use_version_reader, versions)
from .core.checks import (DEFAULT_DIGITS, SWEEP_DIGITS, design_map_argument, digits_setting,
                          geometry_argument, geometry_name, leg_length, rho1_interval,
                          route_setting, slice_rho1, stroke_limits)
from .core.errors import ArtifactError, ConfigError, ConfigFileError
from .core.exact import canonical_decimal
from .core.geometry import PARAMETERS, Geometry
from .core.polys import DK as DK_RING
from .core.verdicts import RangeCompleteness, SliceCompleteness
from .maps.aspects import located_modes
from .maps.connect import connectivity, motion_table, pair_rows
from .maps.figures import draw_cspace, draw_joint
from .workflow.config import CONTRACT, read_joint_limits
from .workflow.folders import check_results_folder
from .workflow.stages import RESULTS, STAGES, check_stage_inputs, stage_runner
from .workflow.startup import installed_version

# the installed versions every sidecar records, read as the stage commands read them (without
# importing importlib.metadata: a fifth of a second of a new kernel's first call)
use_version_reader(installed_version)

RASTER = {"box": None, "resolution": int(CONTRACT["modes.resolution"].default),
          "config_resolution": int(CONTRACT["modes.cspace_resolution"].default)}
# the stages of one slice a Slice runs: its folder (or the geometry's derive/), and parameters
# it holds (the trajectory, aspects and connect stages take more, from the config)
SLICE_STAGES = ("derive",) + tuple(
    name for name, st in STAGES.items()
    if all("{rho1}" in p and "{cusp}" not in p for p in st.outputs.values())
    and set(st.params) <= {"geometry", "rho1", "method", "digits", "tolerance", "raster"})


def run_stage(stage: str, root: Path, values: dict, many: dict | None = None,
              reuse: bool = False, log: Callable[[str], None] | None = None,
              on_run: Callable[[], None] | None = None, **wildcards) -> dict[str, Path]:
    """Run one stage of the registry in ``root`` (its inputs are the registry's paths of the
    stages before it, under ``root``; ``many``: the lists of files of inputs that take several):
    ``values`` holds its parameters; returns its outputs. Before it runs, every input is checked
    against its sidecar, as the stage commands check theirs (:func:`check_stage_inputs`), and
    every output is before it is returned (a file that does not match its sidecar: an
    :class:`ArtifactError`). With ``reuse``, the stage is not run when its sidecar vouches for
    the files on disk (:func:`vouched`: its inputs are then the bytes it read when it ran,
    checked then). ``log``: where the lines the stage prints go (instead
    of standard output and error); ``on_run``: called when the stage runs (not when reused)."""
    st = STAGES[stage]
    fmt = {k: str(v) for k, v in wildcards.items()}
    outputs = {k: root / pattern.format(**fmt) for k, pattern in st.outputs.items()}
    inputs = {k: (many or {}).get(k) or str(root / STAGES[src[0]].outputs[src[1]].format(
        **fmt)) for k, src in st.inputs.items()}
    params = {k: values[k] for k in st.params}
    job = job_parameters(params)
    if not (reuse and vouched(stage, inputs, outputs, params)):
        check_stage_inputs(stage, inputs, job)
        if on_run is not None:
            on_run()
        for p in outputs.values():
            p.parent.mkdir(parents=True, exist_ok=True)
        with _lines_to(log):
            stage_runner(stage)(**inputs, **params, **{k: str(v) for k, v in outputs.items()})
    read_sidecar(outputs["sidecar"])
    for name, p in outputs.items():
        if name != "sidecar":
            check_input(p, job)             # the sidecar vouches for what is returned
    return outputs


# --- what a sidecar vouches for --------------------------------------------------------------

def vouched(stage: str, inputs: dict, outputs: dict[str, Path], params: dict) -> bool:
    """Whether the sidecar on disk of ``stage`` vouches for its outputs as this job's: it
    lists exactly these outputs, all present; it was written by the same versions
    (:func:`rpr3alg.core.artifacts.versions`); the inputs it records are among this job's,
    with the checksums they have now (and every file of an input that takes several is among
    them); it records this job's parameters (:func:`recorded_as`). Whether the outputs still
    match their checksums is not asked here: :func:`run_stage` checks them and refuses the
    ones that do not (an error, not a silent repair)."""
    sc = Path(outputs["sidecar"])
    if not sc.is_file() or not all(Path(p).exists() for p in outputs.values()):
        return False
    doc = read_sidecar(sc)          # a damaged sidecar is an ArtifactError naming it
    if doc.get("versions") != versions():
        return False
    same = os.path.abspath
    made = {same(p) for p in sidecar_files(sc, doc, "outputs")}
    if made != {same(p) for k, p in outputs.items() if k != "sidecar"}:
        return False
    given = {same(f): f for v in inputs.values() for f in (v if isinstance(v, list) else [v])}
    read = {same(p): digest for p, digest in sidecar_files(sc, doc, "inputs").items()}
    several = {same(f) for v in inputs.values() if isinstance(v, list) for f in v}
    if not (set(read) <= set(given) and several <= set(read)):
        return False
    if any(sha256(given[p]) != digest for p, digest in read.items()):
        return False
    recorded = doc.get("parameters")
    return isinstance(recorded, dict) and all(recorded_as(k, v, recorded)
                                              for k, v in params.items())


def _same_fraction(text: object, value: object) -> bool:
    try:
        return Fraction(str(text)) == Fraction(str(value))
    except (ValueError, ZeroDivisionError):
        return False


def recorded_as(name: str, value: object, recorded: dict) -> bool:
    """Whether a sidecar's ``recorded`` parameters hold the stage parameter ``name`` =
    ``value`` as the stages write it (``digits`` as ``precision_digits`` or ``digits``, a
    range as ``from``/``to``/``step``, a default tolerance or box by its ``*_source``, ...).
    A parameter the stages do not record, or one this function does not know, is not vouched
    for (the stage runs again)."""
    r = recorded
    if name == "geometry":          # also pinned by the folder (check_results_folder)
        want = {"geometry": value.as_text(), "h2": str(value.h2), "name": value.name,
                "p": str(value.p)}
        return all(r.get(k, w) == w for k, w in want.items())
    if name == "rho1":              # a sidecar without it lies in its slice's folder
        return r.get("rho1", canonical_decimal(value)) == canonical_decimal(value)
    if name == "method":
        return r.get("method") == value
    if name == "digits":
        return r.get("precision_digits", r.get("digits")) == value
    if name in ("batch", "batches"):
        return r.get(name) == value
    if name == "rho1_range":
        lo, hi, *step = value
        return (r.get("from") == str(lo) and r.get("to") == str(hi)
                and r.get("step") == (str(step[0]) if step else None))
    if name == "tolerance":
        if value is None:
            return r.get("tolerance_source") not in (None, "config")
        return r.get("tolerance_source") == "config" and _same_fraction(r.get("tolerance"),
                                                                        value)
    if name == "raster":
        box = value["box"]
        if box is None:
            ok = r.get("box_source") not in (None, "config")
        else:
            ok = (r.get("box_source") == "config" and isinstance(r.get("box"), list)
                  and len(r["box"]) == len(box)
                  and all(_same_fraction(a, b) for a, b in zip(r["box"], box)))
        return ok and all(r.get(k) == value[k] for k in ("resolution", "config_resolution"))
    if name == "entries":
        return r.get("entries") == json.loads(json.dumps(value))
    return False


# --- progress: the stages' lines to a bar and a log ------------------------------------------

class _LineSink(io.TextIOBase):
    """A text stream that hands each complete line to ``log``."""

    def __init__(self, log: Callable[[str], None]):
        self.log, self.part = log, ""

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        *lines, self.part = (self.part + text).split("\n")
        for line in lines:
            if line.strip():
                self.log(line)
        return len(text)

    def flush(self) -> None:
        pass


@contextlib.contextmanager
def _lines_to(log: Callable[[str], None] | None) -> Iterator[None]:
    """Standard output and error of a stage to ``log`` (line by line), when one is given."""
    if log is None:
        yield
        return
    sink = _LineSink(log)
    try:
        with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            yield
    finally:
        if sink.part.strip():
            log(sink.part)


def _tqdm():
    """tqdm's notebook widget where ipywidgets is installed (tqdm.auto warns without it), its
    text bar otherwise."""
    import importlib.util
    if importlib.util.find_spec("ipywidgets") is not None:
        from tqdm.auto import tqdm
    else:
        from tqdm import tqdm
    return tqdm


FRACTION_DONE = re.compile(r"\b(\d+)/(\d+)\b")     # "slice 7/40", "200/1000 slices"


class _Task:
    """The progress of one call of the API: a bar over the stages it may run, shown from the
    first stage that runs (a call that only reads what the workdir holds shows none), advanced
    within a stage by the ``k/n`` of its log lines and redrawn every second (its clock)."""

    def __init__(self, desc: str, total: int, enabled: bool, log: list):
        self.desc, self.done, self.total, self.log = desc, 0, max(total, 1), log
        self.enabled, self.bar = enabled, None
        self.lock, self.stop = threading.Lock(), threading.Event()

    def more(self, stages: int) -> None:
        with self.lock:
            self.total += stages
            if self.bar is not None:
                self.bar.total = self.total
                self.bar.refresh()

    def running(self, stage: str) -> None:
        """``stage`` runs (its files are not reused): the bar shows it."""
        if not self.enabled:
            return
        with self.lock:
            if self.bar is None:
                self.bar = _tqdm()(total=self.total, desc=self.desc, leave=False,
                                   file=sys.stderr, dynamic_ncols=True,
                                   bar_format="{desc}: {percentage:3.0f}%|{bar}| "
                                              "[{elapsed}{postfix}]")
                threading.Thread(target=self._clock, daemon=True).start()
            self.bar.n = self.done
            self.bar.set_postfix_str(stage)

    def _clock(self) -> None:
        while not self.stop.wait(1.0):
            with self.lock:
                if self.bar is not None:
                    self.bar.refresh()

    def line(self, stage: str, text: str) -> None:
        self.log.append(f"{stage}: {text}")
        found = FRACTION_DONE.search(text)
        if found and 0 < int(found[1]) <= int(found[2]):
            self._at(self.done + int(found[1]) / int(found[2]))

    def end(self) -> None:
        self.done += 1
        self._at(self.done)

    def _at(self, n: float) -> None:
        with self.lock:
            if self.bar is not None:
                self.bar.n = min(n, self.total)
                self.bar.refresh()

    def close(self) -> None:
        self.stop.set()
        with self.lock:
            if self.bar is not None:
                self.bar.close()


# --- tables and errors in the API's terms ----------------------------------------------------

class Table(pd.DataFrame):
    """A DataFrame read from an artifact that shows (``repr``, and in a notebook) only the
    columns a person reads (``shown``); every column is still there (``t.columns``,
    ``t["alpha_ball"]``, ``t.full()``). Any operation on it gives a plain DataFrame."""

    _metadata = ["shown"]

    @property
    def _constructor(self):
        return pd.DataFrame

    @classmethod
    def of(cls, frame: pd.DataFrame, shown: list[str]) -> "Table":
        """``frame`` as a Table showing the columns ``shown`` (those it has), its attrs kept."""
        t = cls(frame)
        t.attrs.update(frame.attrs)
        t.shown = [c for c in shown if c in frame.columns]
        return t

    def full(self) -> pd.DataFrame:
        """Every column, as a plain DataFrame."""
        return pd.DataFrame(self)

    def _hidden(self) -> list[str]:
        return [c for c in self.columns if c not in getattr(self, "shown", self.columns)]

    def _note(self) -> str:
        hidden = self._hidden()
        return (f"[{len(hidden)} more column(s) not shown: {', '.join(map(str, hidden))}; "
                ".full() shows every column]")

    def __repr__(self) -> str:
        if not self._hidden():
            return super().__repr__()
        return f"{self[self.shown]!r}\n{self._note()}"

    def _repr_html_(self) -> str | None:
        if not self._hidden():
            return super()._repr_html_()
        html = self[self.shown]._repr_html_()
        return None if html is None else html + f"<p><small>{self._note()}</small></p>"


def _numbers(frame: pd.DataFrame, columns: tuple[str, ...]) -> pd.DataFrame:
    """The exact decimal text columns of an artifact as floats, the text kept in
    ``<column>_text`` (at the end)."""
    for c in columns:
        text = frame[c].astype(str)
        frame[c] = [float(Fraction(t)) for t in text]
        frame[f"{c}_text"] = text
    return frame


def _read(path: Path, exact: tuple[str, ...] = (), shown: list[str] | None = None):
    frame = _numbers(pd.read_csv(path, dtype={c: str for c in exact}), exact)
    return frame if shown is None else Table.of(frame, shown)


def in_api_words(exc: ConfigError, call: str) -> ConfigError:
    """The same error (its class, key, value and rule) worded for the API: the argument of
    ``call`` rather than the config key (``geometries.NAME.d1``: ``argument d1 of
    Manipulator.from_text(...)``)."""
    key = str(exc.key)
    parts = key.split(".")
    text = None
    if parts[0] == "geometries" and len(parts) >= 3:
        name = ".".join(parts[2:])
    elif parts[0] == "geometries" and len(parts) == 2 and isinstance(exc.value, dict):
        missing = [k for k in PARAMETERS if k not in exc.value]
        name = missing[0] if missing else key
        text = (f"{call} lacks the argument(s) {', '.join(missing)} (given: "
                f"{', '.join(map(str, exc.value)) or 'none'}; a manipulator takes "
                f"{', '.join(PARAMETERS)})")
    elif key == "geometries":
        name = "name"
    else:
        name = key
    new = type(exc).__new__(type(exc))
    new.__dict__.update(exc.__dict__)
    new.key = name
    Exception.__init__(new, text or f"argument {name} of {call} = {exc.value!r} {exc.rule}")
    return new


@contextlib.contextmanager
def _arguments(call: str) -> Iterator[None]:
    """Argument checks whose errors speak of ``call``'s arguments (not of config keys)."""
    try:
        yield
    except ConfigFileError:
        raise
    except ConfigError as exc:
        raise in_api_words(exc, call) from None


# the columns a person reads of the wide tables (the others stay, out of the repr)
CUSPS_SHOWN = ["cusp", "alpha_deg", "theta1_deg", "rho2", "rho3", "radius", "multiplicity"]
SWEEP_SHOWN = ["rho1", "cusps", "route"]
CRITICAL_SHOWN = ["rho1_lo", "rho1_hi", "cusps_before", "cusps_after", "width", "kind"]
MODES_SHOWN = ["mode", "alpha_deg", "theta1_deg", "B1x", "B1y", "det_sign"]
PAIRS_SHOWN = ["mode_i", "mode_j", "connected", "aspect_i", "aspect_j", "min_abs_det", "reason"]


def _closed(fig):
    """``fig`` taken out of pyplot's figures (still drawn, saved and shown as the value of a
    cell): a notebook shows it once, as the cell's value, not a second time as an open
    figure."""
    import matplotlib.pyplot as plt
    plt.close(fig)
    return fig


class Manipulator:
    """A 3-RPR geometry, checked as the config checks it, with its slices, sweeps and critical
    values as DataFrames.

    Parameters
    ----------
    geometry : Geometry
        The manipulator (:class:`rpr3alg.core.geometry.Geometry`); :meth:`from_text` builds one
        from decimal text.
    workdir : str or Path, optional
        Where the artifacts go, in the workflow's layout (``workdir/results/NAME/...``; made if
        missing); a temporary folder by default. It belongs to one geometry. An existing one is
        reused: what its sidecars vouch for is read, not computed again.
    root : str or Path, optional
        The older name of ``workdir`` (deprecated: warns).

    Attributes
    ----------
    workdir : Path
        The folder of the artifacts.
    log : list of str
        The lines the stages it ran printed, as ``stage: line``.
    progress : bool
        Whether running stages show a progress bar (True; tqdm's ``TQDM_DISABLE=1`` hides it
        too).

    Raises
    ------
    ConfigError
        A geometry that is no manipulator, a name that cannot be a folder, a ``workdir`` that
        is a file or holds another geometry's results (worded for the API's arguments).
    """

    def __init__(self, geometry: Geometry, workdir: str | Path | None = None,
                 root: str | Path | None = None, *, _call: str = "Manipulator(...)"):
        self._call = _call
        workdir = _workdir_argument(workdir, root, _call)
        with _arguments(_call):
            self.geometry = geometry_argument(geometry)
            geometry_name(self.geometry.name, "name")     # the folder results/NAME/ of workdir
        self._tmp = None
        if workdir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="rpr3alg-")
            workdir = self._tmp.name
        try:
            self.workdir = Path(workdir)
        except TypeError:
            raise in_api_words(ConfigError("workdir", workdir, "must be a folder (a str or a "
                                           "Path)"), _call) from None
        if self.workdir.exists() and not self.workdir.is_dir():
            raise in_api_words(ConfigError("workdir", str(workdir), "is a file, not a folder: "
                                           "give a folder (it is made if missing)"), _call)
        self._sweep: tuple | None = None  # the arguments of the last sweep() (explorer())
        self.log: list[str] = []
        self.progress = True
        self._task_now: _Task | None = None

    @classmethod
    def from_text(cls, name: str = "manipulator", workdir: str | Path | None = None,
                  root: str | Path | None = None, **values) -> "Manipulator":
        """A manipulator from decimal text: ``Manipulator.from_text("paper", A2x="15.91", ...)``.

        Parameters
        ----------
        name : str
            The geometry's name (its folder ``results/NAME/``).
        workdir : str or Path, optional
            As for :class:`Manipulator` (``root``: its older name, deprecated).
        **values
            ``A2x, A3x, A3y, d1, d2, d3``: decimal text or exact numbers (never binary floats).

        Returns
        -------
        Manipulator
        """
        call = "Manipulator.from_text(...)"
        workdir = _workdir_argument(workdir, root, call)
        with _arguments(call):
            g = Geometry.from_text(geometry_name(name, "name"), values)
        return cls(g, workdir, _call=call)

    @property
    def root(self) -> Path:
        """The older name of :attr:`workdir` (deprecated)."""
        warnings.warn("Manipulator.root is deprecated: it is named workdir now", FutureWarning,
                      stacklevel=2)
        return self.workdir

    def __repr__(self) -> str:
        vals = ", ".join(f"{k}={canonical_decimal(getattr(self.geometry, k))}"
                         for k in PARAMETERS)
        return f"Manipulator({self.geometry.name!r}, {vals})"

    def _values(self) -> dict:
        return {"geometry": self.geometry}

    @contextlib.contextmanager
    def _task(self, desc: str, stages: int) -> Iterator[_Task]:
        """The progress bar of a call (a call within another adds its stages to the outer
        one's bar)."""
        if self._task_now is not None:
            self._task_now.more(stages)
            yield self._task_now
            return
        self._task_now = _Task(f"{self.geometry.name}: {desc}", stages, self.progress,
                               self.log)
        try:
            yield self._task_now
        finally:
            self._task_now.close()
            self._task_now = None

    def _run(self, stage: str, values: dict, many: dict | None = None,
             **wildcards) -> dict[str, Path]:
        # the workflow's rule: results/NAME/ holds the results of one geometry, on every call
        with _arguments(self._call):
            check_results_folder(self.geometry, self.workdir / RESULTS, "name",
                                 self.geometry.name)
        with self._task(stage, 1) if self._task_now is None else contextlib.nullcontext():
            task = self._task_now
            out = run_stage(stage, self.workdir, {**self._values(), **values}, many,
                            reuse=True, log=lambda line: task.line(stage, line),
                            on_run=lambda: task.running(stage), geometry=self.geometry.name,
                            **wildcards)
            task.end()
        return out

    def slice(self, rho1, route: str = "paper", digits: int = DEFAULT_DIGITS,
              method: str | None = None) -> "Slice":
        """The slice at leg length ``rho1``, computed when its tables are first asked for.

        Parameters
        ----------
        rho1 : str, int, Decimal or Fraction
            The slice, exact (decimal text, an int, a Decimal or a Fraction).
        route : {"paper", "kernel"}
            McAree's condition (the paper's degree-96 resultant) or the kernel's tangency
            (degree 46, the same ``Q``).
        digits : int
            Decimal digits of the certified balls (raised by the stages where undecided).
        method : str, optional
            The older name of ``route``, still accepted.

        Returns
        -------
        Slice
        """
        with _arguments("Manipulator.slice(...)"):
            return Slice(self, slice_rho1(rho1, "rho1"), route_setting(route, method=method),
                         digits_setting(digits, "digits"))

    def sweep(self, start, stop, step, digits: int = SWEEP_DIGITS) -> pd.DataFrame:
        """The certified cusp count of every slice ``start, start + step, ..., <= stop``, as a
        ``sweeps:`` entry of the config gives; :meth:`explorer` then writes its HTML page.

        Parameters
        ----------
        start, stop, step : str, int, Decimal or Fraction
            The range of ``rho1`` and its step, exact.
        digits : int
            Decimal digits of the certified balls.

        Returns
        -------
        pandas.DataFrame
            The sweep stage's ``sweep.csv`` (``rho1`` as a float, its exact text in
            ``rho1_text``, ``cusps``, ``route``), with in ``attrs``: ``cusps``
            (``sweep_cusps.csv``), ``critical`` (:meth:`critical_values` of the range) and
            ``complete`` (the range's completeness verdict).
        """
        with _arguments("Manipulator.sweep(...)"):
            lo, hi, st = rho1_interval(start, stop, step, ("start", "stop", "step"))
            digits = digits_setting(digits, "digits")
        values = {"rho1_range": (lo, hi, st), "digits": digits, "batch": 0, "batches": 1}
        with self._task(f"sweep {canonical_decimal(lo)}..{canonical_decimal(hi)}", 2):
            crit = self.critical_values(lo, hi, digits)
            batch = self._run("sweep_batch", values, batch=0)
            out = self._run("sweep", values, many={"batches": [str(batch["table"])],
                                                    "batch_cusps": [str(batch["cusps"])]})
        frame = _read(out["sweep"], ("rho1",), SWEEP_SHOWN)
        frame.attrs.update(critical=crit, complete=crit.attrs["complete"],
                           cusps=_read(out["cusps"], ("rho1",), ["rho1"] + CUSPS_SHOWN))
        self._sweep = (lo, hi, st, digits)
        return frame

    def explorer(self) -> Path:
        """The explorer page of the last :meth:`sweep` (``explorer.html``, self-contained: open
        it from the file system, no network).

        Returns
        -------
        Path
            The page.

        Raises
        ------
        ArtifactError
            When this manipulator has run no sweep.
        """
        if self._sweep is None:
            table = self.workdir / STAGES["sweep"].outputs["sweep"].format(
                geometry=self.geometry.name)
            raise ArtifactError(f"{table}: explorer() draws the last sweep of this Manipulator, "
                                "and it has run none: run sweep() first (m.sweep(start, stop, "
                                "step)), then explorer()")
        with self._task("explorer", 1):
            self.sweep(*self._sweep)  # its files again (critical_values() may have replaced some)
            return self._run("explorer", {})["html"]

    def joint_limits(self, rho1=None, rho2=None, rho3=None, shape: str = "cube",
                     stroke: str | None = None, start=None, stop=None,
                     tolerance="1e-6") -> pd.DataFrame:
        """Joint limits free of singularity, proved: the largest cube (``shape="cube"``) or a
        largest box (``"box"``) of the joint space about the point ``(rho1, rho2, rho3)``, or
        with ``stroke="common"`` the widest stroke ``[lo, hi]`` of all three legs within
        ``[start, stop]`` (a ``joint_limits:`` entry of the config).

        Parameters
        ----------
        rho1, rho2, rho3 : str, int, Decimal or Fraction, optional
            The joint point the cube or box is about (not with ``stroke``).
        shape : {"cube", "box"}
            The largest cube centred at the point, or a maximal box holding it.
        stroke : {"common"}, optional
            The widest common stroke of the three legs instead.
        start, stop : optional
            The range searched for the common stroke.
        tolerance : str
            The largest ``r_hi / r_lo - 1``.

        Returns
        -------
        pandas.DataFrame
            The stage's row (``joint_limits.csv``: the endpoints as floats and as exact text,
            ``*_exact``, ``r_lo <= r <= r_hi``, the assembly modes inside), with the answer in full
            (witnesses, proof) in ``attrs["answer"]`` and the figure in ``attrs["png"]``.
        """
        entry = {"geometry": self.geometry.name, "tolerance": tolerance}
        given = {"rho1": rho1, "rho2": rho2, "rho3": rho3, "from": start, "to": stop,
                 "stroke": stroke, "shape": None if stroke is not None else shape}
        entry.update({k: v for k, v in given.items() if v is not None})
        names = {"from": "start", "to": "stop"}     # the config's keys, the API's arguments
        try:
            (checked,) = read_joint_limits({"joint_limits": [entry]},
                                           {self.geometry.name: self.geometry})
        except ConfigError as exc:
            key = exc.key.removeprefix("joint_limits[0]").lstrip(".") or "joint_limits"
            raise in_api_words(ConfigError(names.get(key, key), exc.value, exc.rule),
                               "Manipulator.joint_limits(...)") from None
        with self._task("joint limits", 2):
            self._run("derive", {})
            out = self._run("joint_limits", {"entries": [checked.as_json()]})
        head = pd.read_csv(out["table"], nrows=0).columns
        frame = pd.read_csv(out["table"], keep_default_na=False,
                            dtype={c: str for c in head if c.endswith("_exact")
                                   or c in ("shape", "proof", "optimum", "note")})
        frame.attrs.update(answer=read_sidecar(out["sidecar"])["summary"]["entries"][0],
                           png=out["png"])
        return frame

    def design_map(self, vary: dict, rho1, name: str = "design_map", tolerance="1e-6",
                   boundaries: bool = True, digits: int = SWEEP_DIGITS) -> pd.DataFrame:
        """A design map about this manipulator (a ``design_maps:`` entry of the config): which
        designs of a family are cuspidal, and how many cusps their slices reach.

        Parameters
        ----------
        vary : dict
            One or two design parameters (of ``A2x, A3x, A3y, d1, d2, d3``), each with
            ``[from, to, count]``: ``{"d2": ["10", "25", 31]}``; the others this geometry's.
        rho1 : [from, to]
            The range of ``rho1`` of every design.
        name : str
            The map's folder ``results/design/NAME/``.
        tolerance : str
            The boundaries' relative width (in ``[1e-12, 0.1]``).
        boundaries : bool
            Locate the boundaries between neighbouring designs that differ.
        digits : int
            Decimal digits of the certified balls.

        Returns
        -------
        pandas.DataFrame
            ``map.csv``: for each design its largest number of cusps over the range (proved
            from its exact critical values), the interval of ``rho1`` where it is reached,
            ``cuspidal``, ``complete`` (the range proof's verdict), or a hole's reason; in
            ``attrs``: ``boundaries`` (``boundaries.csv``), ``verdict`` (the summary of
            ``map.json``) and ``png`` (the figure).
        """
        with _arguments("Manipulator.design_map(...)"):
            m = design_map_argument(name, self.geometry, vary, rho1, tolerance, boundaries,
                                    digits)
        entry, at = m.as_json(), {"design": m.name, "batch": 0}
        with self._task(f"design map {m.name}", 3):
            grid = self._run("design_map_batch", {"design_map": entry, "batch": 0,
                                                  "batches": 1}, **at)
            bounds = self._run("design_map_boundaries", {"design_map": entry, "batch": 0,
                                                         "batches": 1},
                               many={"grid": [str(grid["table"])]}, **at)
            out = self._run("design_map", {"design_map": entry},
                            many={"grid": [str(grid["table"])],
                                  "boundaries": [str(bounds["table"])]}, design=m.name)
        frame = pd.read_csv(out["table"], dtype=str, keep_default_na=False)
        frame.attrs.update(
            boundaries=pd.read_csv(out["boundaries_table"], dtype=str, keep_default_na=False),
            verdict=read_sidecar(out["sidecar"])["summary"], png=out["png"])
        return frame

    def critical_values(self, start, stop, digits: int = SWEEP_DIGITS) -> pd.DataFrame:
        """Every ``rho1`` in ``[start, stop]`` where the cusp count changes.

        Parameters
        ----------
        start, stop : str, int, Decimal or Fraction
            The range of ``rho1``, exact.
        digits : int
            Decimal digits of the certified balls.

        Returns
        -------
        pandas.DataFrame
            The critical stage's ``critical_rho1.csv``: each critical value in the interval
            ``[rho1_lo, rho1_hi]`` (floats, their exact text in ``rho1_lo_text``,
            ``rho1_hi_text``), ``cusps_before``, ``cusps_after``, ``width``, ``kind``; the
            range's completeness verdict in ``attrs["complete"]``.
        """
        with _arguments("Manipulator.critical_values(...)"):
            lo, hi = rho1_interval(start, stop, keys=("start", "stop", ""))
            digits = digits_setting(digits, "digits")
        values = {"rho1_range": (lo, hi), "digits": digits}
        with self._task(f"critical values {canonical_decimal(lo)}..{canonical_decimal(hi)}", 4):
            self._run("derive", {})
            self._run("sweep_Q", {})
            comp = self._run("completeness", values)
            out = self._run("critical", values)
        frame = _read(out["table"], ("rho1_lo", "rho1_hi"), CRITICAL_SHOWN)
        frame.attrs["complete"] = RangeCompleteness.read(
            read_sidecar(comp["sidecar"])["summary"]["complete"])
        return frame


def _workdir_argument(workdir, root, call: str):
    """``workdir``, or ``root`` (its older name) with a FutureWarning; not both."""
    if root is None:
        return workdir
    if workdir is not None:
        raise in_api_words(ConfigError("root", str(root), f"and workdir = {str(workdir)!r} are "
                                       "one argument (root is workdir's older name): give "
                                       "workdir only"), call)
    warnings.warn(f"{call}: root= is deprecated, the argument is named workdir now",
                  FutureWarning, stacklevel=3)
    return root


class Slice:
    """One slice of a manipulator: the paper's algorithm (steps 1-7), the singular curves, the
    regions of assembly modes and the figures, each computed when first asked for (or read
    from the workdir, when its sidecars vouch for it)."""

    def __init__(self, m: Manipulator, rho1: Fraction, method: str, digits: int):
        self.manipulator, self.rho1, self.method, self.digits = m, rho1, method, digits
        self.text = canonical_decimal(rho1)

    def _run(self, stage: str) -> dict[str, Path]:
        values = {"rho1": self.rho1, "method": self.method, "digits": self.digits,
                  "tolerance": None, "raster": RASTER}
        m = self.manipulator
        chain = [s for s in ("derive", "resultant", "factor", "roots", "backsub", "cusps",
                             "curves", "modes", "figures") if s != stage and _needed(s, stage)]
        with m._task(f"slice rho1 = {self.text}", len(chain) + 1):
            for before in chain:
                m._run(before, values, rho1=self.text)
            return m._run(stage, values, rho1=self.text)

    def __repr__(self) -> str:
        head = (f"Slice({self.manipulator.geometry.name}, rho1 = {self.text}, {self.method} "
                f"route, {self.digits} digits")
        side = self.manipulator.workdir / STAGES["cusps"].outputs["sidecar"].format(
            geometry=self.manipulator.geometry.name, rho1=self.text)
        if not side.exists():
            return head + ": not computed yet)"
        c = self.complete
        return head + f": {len(self.cusps)} cusps, " + \
            ("complete by proof)" if c.proved else f"completeness {c})")

    def artifacts(self, stage: str) -> dict[str, Path]:
        """The files of a stage of this slice, made if needed:
        ``s.artifacts("figures")["joint_png"]`` is the workflow's ``joint.png``.

        Parameters
        ----------
        stage : str
            A stage of a slice (``derive`` ... ``figures``, ``table``: ``SLICE_STAGES``).

        Returns
        -------
        dict of str to Path
            The stage's outputs by name, as the registry names them.
        """
        if stage not in SLICE_STAGES:
            raise in_api_words(ConfigError("stage", stage, "is not a stage of a slice (stages: "
                                           f"{', '.join(SLICE_STAGES)})"),
                               "Slice.artifacts(...)")
        return self._run(stage)

    # tables
    @property
    def cusps(self) -> pd.DataFrame:
        """``cusps.csv``: the certified cusps (17-digit display columns, the balls as text:
        shown without them, :class:`Table`)."""
        return Table.of(pd.read_csv(self._run("cusps")["cusps"]), CUSPS_SHOWN)

    @property
    def complete(self) -> SliceCompleteness:
        """``proved`` when no cusp lies outside ``Q`` (the slice's completeness proof)."""
        return SliceCompleteness.read(
            read_sidecar(self._run("cusps")["sidecar"])["summary"]["complete"])

    @property
    def curves(self) -> pd.DataFrame:
        """``curves.csv``: the traced singular curves, branch by branch."""
        return pd.read_csv(self._run("curves")["table"])

    @property
    def regions(self) -> pd.DataFrame:
        """``regions.csv``: each region of the joint slice with its certified mode count and
        exact sample point (``sample_rho2``, as text; ``sample_rho2_display``, a float)."""
        return pd.read_csv(self._run("modes")["regions"],
                           dtype={"sample_rho2": str, "sample_rho3": str})

    # figures
    def _figure_inputs(self):
        modes = self._run("modes")
        return modes, read_poly(self._run("derive")["DK"], DK_RING)

    def plot(self):
        """The joint slice (the paper's Fig. 4).

        Returns
        -------
        matplotlib.figure.Figure
            The figure the figures stage saves as ``joint.png``, closed in pyplot (a notebook
            shows it once).
        """
        modes, DK = self._figure_inputs()
        return _closed(draw_joint(self.manipulator.geometry, self.rho1,
                                  pd.read_csv(modes["modes"]), self.curves, self.cusps, DK))

    def plot_cspace(self):
        """The configuration space (the paper's Fig. 3).

        Returns
        -------
        matplotlib.figure.Figure
            The figure the figures stage saves as ``config.png``, closed in pyplot.
        """
        modes, _ = self._figure_inputs()
        return _closed(draw_cspace(self.rho1, self.curves, pd.read_csv(modes["config_modes"]),
                                   pd.read_csv(modes["config_regions"]), self.cusps))

    # at a joint point
    def modes_at(self, rho2, rho3) -> pd.DataFrame:
        """The certified assembly modes at the joint point ``(rho1, rho2, rho3)``.

        Parameters
        ----------
        rho2, rho3 : str, int, Decimal or Fraction
            The joint point in the slice, exact.

        Returns
        -------
        pandas.DataFrame
            One row a mode: ``mode``, ``alpha_deg``, ``theta1_deg``, ``B1x``, ``B1y``,
            ``det_sign`` (of ``det d(rho2, rho3)/d(alpha, theta1)``), and the balls of
            ``alpha``, ``theta1`` as text.
        """
        with _arguments("Slice.modes_at(...)"):
            r2, r3 = leg_length(rho2, "rho2"), leg_length(rho3, "rho3")
        rows = []
        for m in located_modes(self.manipulator.geometry, self.rho1, r2, r3):
            rows.append({"mode": m.number,
                         "alpha_deg": math.degrees(float(m.pose.alpha.mid())),
                         "theta1_deg": math.degrees(float(m.pose.theta1.mid())),
                         "B1x": float(m.pose.x.mid()), "B1y": float(m.pose.y.mid()),
                         "det_sign": "+" if m.sign > 0 else "-",
                         "alpha": m.pose.alpha.str(20), "theta1": m.pose.theta1.str(20)})
        return Table.of(pd.DataFrame(rows, columns=MODES_SHOWN + ["alpha", "theta1"]),
                        MODES_SHOWN)

    def connectivity(self, rho2, rho3, limits=None, motion: str = "slice") -> pd.DataFrame:
        """Which modes of ``(rho1, rho2, rho3)`` are joined without a singularity within the
        leg strokes.

        Parameters
        ----------
        rho2, rho3 : str, int, Decimal or Fraction
            The joint point in the slice, exact.
        limits : [lo, hi], optional
            The stroke of every leg; none by default.
        motion : {"slice", "joint"}
            ``rho1`` fixed, or all three legs moving.

        Returns
        -------
        pandas.DataFrame
            The connect stage's ``connectivity.csv`` rows (``mode_i, mode_j, connected``:
            ``yes``, ``no`` (a proof) or ``undecided``, ...), the proved motions in
            ``attrs["motions"]``, one DataFrame per joined pair.
        """
        g = self.manipulator.geometry
        with _arguments("Slice.connectivity(...)"):
            r2, r3 = leg_length(rho2, "rho2"), leg_length(rho3, "rho3")
            c = connectivity(g, self.rho1, r2, r3, stroke_limits(limits), motion)
        frame = Table.of(pd.DataFrame(pair_rows(1, c, {})), PAIRS_SHOWN)
        frame.attrs["motions"] = {(p.i, p.j): motion_table(g, p) for p in c.pairs
                                  if p.connected == "yes"}
        return frame


def _needed(before: str, stage: str) -> bool:
    """Whether ``before`` feeds ``stage`` (directly or not) in the registry."""
    seen, todo = set(), [stage]
    while todo:
        s = todo.pop()
        for src in STAGES[s].inputs.values():
            if src[0] not in seen:
                seen.add(src[0])
                todo.append(src[0])
    return before in seen

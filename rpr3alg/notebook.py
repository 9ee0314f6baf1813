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
that closes, ...), before any work; errors name the argument. The results folder is guarded as
the workflow guards its own: it belongs to one geometry (:func:`check_results_folder`, on
every call), and every file a stage reads, or the API returns, is checked against its sidecar
as the stage commands check theirs (:func:`check_stage_inputs`). Tables are pandas DataFrames
read from the artifacts (exact text columns kept beside the floats); ``plot()`` and
``plot_cspace()`` return matplotlib figures drawn by the figures stage's own functions.
"""
from __future__ import annotations

import math
import tempfile
from fractions import Fraction
from pathlib import Path

import pandas as pd

from .core.artifacts import check_input, job_parameters, read_poly, read_sidecar, sha256
from .core.checks import (DEFAULT_DIGITS, SWEEP_DIGITS, digits_setting, geometry_argument,
                          geometry_name, leg_length, rho1_interval, route_setting, slice_rho1,
                          stroke_limits)
from .core.errors import ArtifactError, ConfigError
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

RASTER = {"box": None, "resolution": int(CONTRACT["modes.resolution"].default),
          "config_resolution": int(CONTRACT["modes.cspace_resolution"].default)}
# the stages of one slice a Slice runs: its folder (or the geometry's derive/), and parameters
# it holds (the trajectory, aspects and connect stages take more, from the config)
SLICE_STAGES = ("derive",) + tuple(
    name for name, st in STAGES.items()
    if all("{rho1}" in p and "{cusp}" not in p for p in st.outputs.values())
    and set(st.params) <= {"geometry", "rho1", "method", "digits", "tolerance", "raster"})


# what ran in which results folder, with which parameters, on which files: shared by every
# Manipulator of the process, so that two of one folder never take each other's files for theirs
MADE: dict = {}


def run_stage(stage: str, root: Path, values: dict, many: dict | None = None,
              made: dict | None = None, **wildcards) -> dict[str, Path]:
    """Run one stage of the registry in ``root`` (its inputs are the registry's paths of the
    stages before it, under ``root``; ``many``: the lists of files of inputs that take several):
    ``values`` holds its parameters; returns its outputs. Every input is checked against its
    sidecar first, as the stage commands check theirs (:func:`check_stage_inputs`), and every
    output before it is returned. ``made`` remembers what ran: the stage is not run again when
    the same parameters made it from the same input files and its files are still those it
    wrote (by their checksums); otherwise (other parameters, an input or the sidecar rewritten
    since, by another ``Manipulator`` of the folder, an output deleted) it is."""
    st = STAGES[stage]
    fmt = {k: str(v) for k, v in wildcards.items()}
    outputs = {k: root / pattern.format(**fmt) for k, pattern in st.outputs.items()}
    inputs = {k: (many or {}).get(k) or str(root / STAGES[src[0]].outputs[src[1]].format(
        **fmt)) for k, src in st.inputs.items()}
    check_stage_inputs(stage, inputs, job_parameters({k: values[k] for k in st.params}))
    key = (str(Path(root).resolve()), stage, tuple(sorted(fmt.items())))
    params = repr(sorted((k, repr(values[k])) for k in st.params)) + repr(many)
    if made is None or made.get(key) != (params, _state(inputs, outputs)):
        for p in outputs.values():
            p.parent.mkdir(parents=True, exist_ok=True)
        stage_runner(stage)(**inputs, **{k: values[k] for k in st.params},
                            **{k: str(v) for k, v in outputs.items()})
        if made is not None:
            made[key] = (params, _state(inputs, outputs))
    read_sidecar(outputs["sidecar"])
    for name, p in outputs.items():
        if name != "sidecar":
            check_input(p)                  # the sidecar vouches for what is returned
    return outputs


def _state(inputs: dict, outputs: dict[str, Path]) -> tuple:
    """The files a stage read and wrote, as they are now: the checksums of its inputs and of
    its sidecar (which holds its outputs' checksums), and which outputs exist."""
    files = [Path(f) for v in inputs.values() for f in (v if isinstance(v, list) else [v])]
    return (tuple(sha256(f) if f.is_file() else None for f in files),
            sha256(outputs["sidecar"]) if outputs["sidecar"].is_file() else None,
            tuple(p.exists() for p in outputs.values()))


class Manipulator:
    """A 3-RPR geometry, checked as the config checks it, with its slices, sweeps and critical
    values as DataFrames.

    Parameters
    ----------
    geometry : Geometry
        The manipulator (:class:`rpr3alg.core.geometry.Geometry`); :meth:`from_text` builds one
        from decimal text.
    workdir : str or Path, optional
        Where the artifacts go, in the workflow's layout (``results/NAME/...``); a temporary
        folder by default. It belongs to one geometry.

    Raises
    ------
    ConfigError
        A geometry that is no manipulator, a name that cannot be a folder, a ``workdir`` that
        is a file or holds another geometry's results.
    """

    def __init__(self, geometry: Geometry, workdir: str | Path | None = None):
        self.geometry = geometry_argument(geometry)
        geometry_name(self.geometry.name, "name")     # the folder results/NAME/ of workdir
        self._tmp = None
        if workdir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="rpr3alg-")
            workdir = self._tmp.name
        try:
            self.root = Path(workdir)
        except TypeError:
            raise ConfigError("workdir", workdir, "must be a folder (a str or a Path)") from None
        if self.root.exists() and not self.root.is_dir():
            raise ConfigError("workdir", str(workdir), "is a file, not a folder: give a folder "
                              "(it is made if missing)")
        self._sweep: tuple | None = None  # the arguments of the last sweep() (explorer())

    @classmethod
    def from_text(cls, name: str = "manipulator", workdir: str | Path | None = None,
                  **values) -> "Manipulator":
        """A manipulator from decimal text: ``Manipulator.from_text("paper", A2x="15.91", ...)``.

        Parameters
        ----------
        name : str
            The geometry's name (its folder ``results/NAME/``).
        workdir : str or Path, optional
            As for :class:`Manipulator`.
        **values
            ``A2x, A3x, A3y, d1, d2, d3``: decimal text or exact numbers (never binary floats).

        Returns
        -------
        Manipulator
        """
        return cls(Geometry.from_text(geometry_name(name, "name"), values), workdir)

    def __repr__(self) -> str:
        vals = ", ".join(f"{k}={canonical_decimal(getattr(self.geometry, k))}"
                         for k in PARAMETERS)
        return f"Manipulator({self.geometry.name!r}, {vals})"

    def _values(self) -> dict:
        return {"geometry": self.geometry}

    def _run(self, stage: str, values: dict, many: dict | None = None,
             **wildcards) -> dict[str, Path]:
        # the workflow's rule: results/NAME/ holds the results of one geometry, on every call
        check_results_folder(self.geometry, self.root / RESULTS, "name", self.geometry.name)
        return run_stage(stage, self.root, {**self._values(), **values}, many, MADE,
                         geometry=self.geometry.name, **wildcards)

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
            The sweep stage's ``sweep.csv`` (``rho1, cusps, route``), with in ``attrs``:
            ``cusps`` (``sweep_cusps.csv``), ``critical`` (:meth:`critical_values` of the
            range) and ``complete`` (the range's completeness verdict).
        """
        lo, hi, st = rho1_interval(start, stop, step, ("start", "stop", "step"))
        values = {"rho1_range": (lo, hi, st), "digits": digits_setting(digits, "digits"),
                  "batch": 0, "batches": 1}
        crit = self.critical_values(lo, hi, digits)
        batch = self._run("sweep_batch", values, batch=0)
        out = self._run("sweep", values, many={"batches": [str(batch["table"])],
                                                "batch_cusps": [str(batch["cusps"])]})
        frame = pd.read_csv(out["sweep"], dtype={"rho1": str})
        frame.attrs.update(critical=crit, complete=crit.attrs["complete"],
                           cusps=pd.read_csv(out["cusps"], dtype={"rho1": str}))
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
            table = self.root / STAGES["sweep"].outputs["sweep"].format(
                geometry=self.geometry.name)
            raise ArtifactError(f"{table}: explorer() draws the last sweep of this Manipulator, "
                                "and it has run none: run sweep() first (m.sweep(start, stop, "
                                "step)), then explorer()")
        self.sweep(*self._sweep)    # its files again (critical_values() may have replaced some)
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
            The stage's row (``joint_limits.csv``: the endpoints as floats and exact text,
            ``r_lo <= r <= r_hi``, the assembly modes inside), with the answer in full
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
            raise ConfigError(names.get(key, key), exc.value, exc.rule) from None
        self._run("derive", {})
        out = self._run("joint_limits", {"entries": [checked.as_json()]})
        frame = pd.read_csv(out["table"], dtype=str, keep_default_na=False)
        frame.attrs.update(answer=read_sidecar(out["sidecar"])["summary"]["entries"][0],
                           png=out["png"])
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
            The critical stage's ``critical_rho1.csv`` (``rho1_lo, rho1_hi, cusps_before,
            cusps_after, width, kind``), with the range's completeness verdict in
            ``attrs["complete"]``.
        """
        lo, hi = rho1_interval(start, stop, keys=("start", "stop", ""))
        values = {"rho1_range": (lo, hi), "digits": digits_setting(digits, "digits")}
        self._run("derive", {})
        self._run("sweep_Q", {})
        comp = self._run("completeness", values)
        out = self._run("critical", values)
        frame = pd.read_csv(out["table"], dtype={"rho1_lo": str, "rho1_hi": str})
        frame.attrs["complete"] = RangeCompleteness.read(
            read_sidecar(comp["sidecar"])["summary"]["complete"])
        return frame


class Slice:
    """One slice of a manipulator: the paper's algorithm (steps 1-7), the singular curves, the
    regions of assembly modes and the figures, each computed when first asked for."""

    def __init__(self, m: Manipulator, rho1: Fraction, method: str, digits: int):
        self.manipulator, self.rho1, self.method, self.digits = m, rho1, method, digits
        self.text = canonical_decimal(rho1)

    def _run(self, stage: str) -> dict[str, Path]:
        values = {"rho1": self.rho1, "method": self.method, "digits": self.digits,
                  "tolerance": None, "raster": RASTER}
        m = self.manipulator
        for before in ("derive", "resultant", "factor", "roots", "backsub", "cusps", "curves",
                       "modes", "figures"):
            if before == stage:
                break
            if _needed(before, stage):
                m._run(before, values, rho1=self.text)
        return m._run(stage, values, rho1=self.text)

    def __repr__(self) -> str:
        head = (f"Slice({self.manipulator.geometry.name}, rho1 = {self.text}, {self.method} "
                f"route, {self.digits} digits")
        side = self.manipulator.root / STAGES["cusps"].outputs["sidecar"].format(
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
            raise ConfigError("stage", stage, "is not a stage of a slice (stages: "
                              f"{', '.join(SLICE_STAGES)})")
        return self._run(stage)

    # tables
    @property
    def cusps(self) -> pd.DataFrame:
        """``cusps.csv``: the certified cusps (17-digit display columns, the balls as text)."""
        return pd.read_csv(self._run("cusps")["cusps"])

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
        exact sample point."""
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
            The figure the figures stage saves as ``joint.png``.
        """
        modes, DK = self._figure_inputs()
        return draw_joint(self.manipulator.geometry, self.rho1, pd.read_csv(modes["modes"]),
                          self.curves, self.cusps, DK)

    def plot_cspace(self):
        """The configuration space (the paper's Fig. 3).

        Returns
        -------
        matplotlib.figure.Figure
            The figure the figures stage saves as ``config.png``.
        """
        modes, _ = self._figure_inputs()
        return draw_cspace(self.rho1, self.curves, pd.read_csv(modes["config_modes"]),
                           pd.read_csv(modes["config_regions"]), self.cusps)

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
        r2, r3 = leg_length(rho2, "rho2"), leg_length(rho3, "rho3")
        rows = []
        for m in located_modes(self.manipulator.geometry, self.rho1, r2, r3):
            rows.append({"mode": m.number,
                         "alpha_deg": math.degrees(float(m.pose.alpha.mid())),
                         "theta1_deg": math.degrees(float(m.pose.theta1.mid())),
                         "B1x": float(m.pose.x.mid()), "B1y": float(m.pose.y.mid()),
                         "det_sign": "+" if m.sign > 0 else "-",
                         "alpha": m.pose.alpha.str(20), "theta1": m.pose.theta1.str(20)})
        return pd.DataFrame(rows)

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
        c = connectivity(g, self.rho1, rho2, rho3, stroke_limits(limits), motion)
        frame = pd.DataFrame(pair_rows(1, c, {}))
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

"""The config contract: every key, its kind, unit, default and range, in one place
(:data:`CONTRACT`), and the one reader that turns a config (numbers as the text the user wrote,
:mod:`rpr3alg.workflow.loader`) into exact :class:`Settings`.

A key's *kind* says how its value is read (:data:`KINDS`: a whole number in a range, a leg
length, stroke limits, a geometry's name, ...), with the key named in every error; what ties
several keys together (a range's ends, a point inside its strokes, one sweep per geometry) is
checked where the entries become settings. Adding a key: one line here, and its use.

>>> s = settings({"geometries": {"paper": {"A2x": "15.91", "A3x": "0", "A3y": "10",
...               "d1": "17.04", "d2": "16.54", "d3": "20.84"}},
...               "slices": [{"geometry": "paper", "rho1": "17.0"}]})
>>> [(sl.geometry, sl.rho1_text) for sl in s.slices]
[('paper', '17')]
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Callable, Iterable, Mapping

from ..core.checks import (DEFAULT_DIGITS, METHODS, MOTIONS, PRECISION_RANGE, SWEEP_DIGITS,
                           DEFAULT_MAP_TOLERANCE, DesignMap, Limits, design_map_argument,
                           geometry_name, joint_point, leg_length, rho1_interval,
                           slice_rho1, stroke_limits, tolerance_argument, whole_number)
from ..core.errors import ConfigError
from ..core.exact import canonical_decimal, parse_decimal
from ..core.geometry import Geometry
from .folders import check_results_geometries, check_writable
from .loader import load_config
from .stages import RESULTS

AUTO = "auto"               # a default derived from the slice's geometry by its stage
REQUIRED = object()         # a key without default
MAX_SLICES = 5_000          # listed slices (each a chain of jobs); sweeps take more
DIGITS = "decimal digits"
JOBS = "jobs"
JOINT_SHAPES = ("cube", "box")


@dataclass(frozen=True)
class Key:
    """One key of the config contract: its kind (how its value is read, :data:`KINDS`), its
    default (as the text a user would write), what it means, its range or choices, and its unit
    (what a whole number counts). ``a.b`` is a key of the section ``a``; ``a[].b`` a key of
    every entry of the list ``a``."""

    kind: str
    default: object
    help: str
    lo: int | None = None
    hi: int | None = None
    choices: tuple[str, ...] | None = None
    unit: str = ""


# The one config contract: every key, its kind, default and range, in one place. The reader
# (settings) reads it; README and docs describe it; `auto` defaults are derived by the stage.
CONTRACT: dict[str, Key] = {
    "geometries": Key("geometries", REQUIRED, "geometry name -> {A2x, A3x, A3y, d1, d2, d3}, "
                      "decimal text"),
    "slices": Key("list", [], "slices to analyse: [{geometry, rho1}]"),
    "slices[].geometry": Key("geometry", REQUIRED, "a geometry name"),
    "slices[].rho1": Key("rho1", REQUIRED, "the leg length rho1 of the slice"),
    "precision_digits": Key("whole", str(DEFAULT_DIGITS), "decimal digits of the certified balls",
                            *PRECISION_RANGE, unit=DIGITS),
    "route": Key("choice", METHODS[0], "the route: McAree's condition (paper) or the kernel's "
                 "tangency (kernel); the same Q (also accepted as method)", choices=METHODS),
    "curves": Key("section", {}, "the traced singular curves"),
    "curves.tolerance": Key("auto_gap", AUTO, "largest gap along a traced curve in the joint "
                            "plane, or auto (1/1000 of the slice's size)"),
    "modes": Key("section", {}, "the rasters of assembly modes"),
    "modes.box": Key("auto_box", AUTO, "[rho2_min, rho2_max, rho3_min, rho3_max], or auto (the "
                     "reach of the slice)"),
    "modes.resolution": Key("whole", "201", "pixels per side of the joint raster", 11, 2001,
                            unit="pixels per side"),
    "modes.cspace_resolution": Key("whole", "181", "pixels per side of the (alpha, theta1) "
                                   "raster", 11, 2001, unit="pixels per side"),
    "sweeps": Key("list", [], "certified sweeps over rho1: [{geometry, rho1: {from, to, step}}]"),
    "sweeps[].geometry": Key("geometry", REQUIRED, "a geometry name (one sweep per geometry)"),
    "sweeps[].rho1": Key("range", REQUIRED, "{from, to, step}: from, from + step, ..., <= to"),
    "sweeps[].digits": Key("whole", str(SWEEP_DIGITS), "decimal digits of the sweep's balls",
                           *PRECISION_RANGE, unit=DIGITS),
    "sweep_batches": Key("whole", "4", "jobs a sweep is split into", 1, 64, unit=JOBS),
    "completeness": Key("list", [], "completeness proved over a range of rho1 without a sweep: "
                        "[{geometry, from, to}] (a sweep proves its own range)"),
    "completeness[].geometry": Key("geometry", REQUIRED, "a geometry name (one range per "
                                   "geometry)"),
    "completeness[].from": Key("any", REQUIRED, "the range's lowest rho1"),
    "completeness[].to": Key("any", REQUIRED, "the range's highest rho1"),
    "completeness[].digits": Key("whole", str(SWEEP_DIGITS), "decimal digits of the exceptional "
                                 "values' balls", *PRECISION_RANGE, unit=DIGITS),
    "trajectories": Key("list", [], "loops around cusps: [{geometry, rho1, cusp, radius, "
                        "contrast}]"),
    "trajectories[].geometry": Key("geometry", REQUIRED, "a geometry name"),
    "trajectories[].rho1": Key("rho1", REQUIRED, "a slice of the config's slices"),
    "trajectories[].cusp": Key("label", REQUIRED, "a cusp label (A, B, ...) of the slice's "
                               "cusps.csv"),
    "trajectories[].radius": Key("positive", "0.5", "radius of the loop in the joint plane"),
    "trajectories[].contrast": Key("boolean", True, "also a loop of the same radius around no "
                                   "cusp"),
    "connect": Key("list", [], "joint points whose assembly modes are joined without "
                   "singularity, within leg strokes: [{geometry, rho1, rho2, rho3, limits, "
                   "motion}]"),
    "connect[].geometry": Key("geometry", REQUIRED, "a geometry name"),
    "connect[].rho1": Key("any", REQUIRED, "the point's rho1: a slice of the config's slices "
                          "(the results go to its folder)"),
    "connect[].rho2": Key("any", REQUIRED, "the point's rho2"),
    "connect[].rho3": Key("any", REQUIRED, "the point's rho3"),
    "connect[].limits": Key("limits", None, "[rho_min, rho_max]: every leg stays inside during "
                            "the motion; the point strictly inside (none: no limits)"),
    "connect[].motion": Key("any", MOTIONS[0], "slice (rho1 fixed: the slice's torus) or joint "
                            "(all three legs move; needs limits with rho_min > 0)",
                            choices=MOTIONS),
    "joint_limits": Key("list", [], "singularity-free joint limits, proved (Section 5's design "
                        "use): [{geometry, rho1, rho2, rho3, shape}] for a cube or a box about a "
                        "point, [{geometry, stroke: common}] for one stroke of all three legs"),
    "joint_limits[].geometry": Key("geometry", REQUIRED, "a geometry name"),
    "joint_limits[].rho1": Key("any", None, "the point's rho1 (a cube or a box)"),
    "joint_limits[].rho2": Key("any", None, "the point's rho2"),
    "joint_limits[].rho3": Key("any", None, "the point's rho3"),
    "joint_limits[].shape": Key("choice", JOINT_SHAPES[0], "cube (the largest centred at the "
                                "point) or box (a largest box holding it, each face touching the "
                                "singularity surface)", choices=JOINT_SHAPES),
    "joint_limits[].stroke": Key("choice", None, "common: the widest [lo, hi] with [lo, hi]^3 "
                                 "singularity-free and inside the workspace (no point then)",
                                 choices=("common",)),
    "joint_limits[].from": Key("any", None, "the common stroke's lowest lo (default: 0)"),
    "joint_limits[].to": Key("any", None, "the common stroke's highest hi (default: the legs' "
                             "longest reach)"),
    "joint_limits[].tolerance": Key("positive", "1e-6", "the bounds' relative gap: r_hi at "
                                    "most (1 + tolerance) r_lo"),
    "panels": Key("list", [], "small multiples of slices: [{geometry, rho1: [values]}]"),
    "panels[].geometry": Key("geometry", REQUIRED, "a geometry name (one panel per geometry)"),
    "panels[].rho1": Key("rho1s", REQUIRED, "the slices of the panel"),
    "conjecture": Key("section", None, "the conjecture study over random geometry-slice pairs"),
    "conjecture.seed": Key("whole", "1", "seed of the random pairs", 0, 2**31),
    "conjecture.geometries": Key("whole", "250", "random geometries", 1, 100_000,
                                 unit="geometries"),
    "conjecture.slices": Key("whole", "4", "random slices per geometry", 1, 1000,
                             unit="slices per geometry"),
    "conjecture.batches": Key("whole", "8", "jobs of the study", 1, 256, unit=JOBS),
    "conjecture.digits": Key("whole", str(SWEEP_DIGITS), "decimal digits of the balls",
                             *PRECISION_RANGE, unit=DIGITS),
    "design_maps": Key("list", [], "maps of a family of designs: one or two design parameters "
                       "varied over a grid, each design's maximum cusps over a range of rho1 "
                       "(proved from its exact critical values), the boundaries between them"),
    "design_maps[].name": Key("name", REQUIRED, "the map's name (its folder results/design/"
                              "NAME/)"),
    "design_maps[].geometry": Key("geometry", REQUIRED, "the base design (its other parameters)"),
    "design_maps[].vary": Key("any", REQUIRED, "{PARAM: [from, to, count]}: one or two of A2x, "
                              "A3x, A3y, d1, d2, d3, each with count designs from from to to"),
    "design_maps[].rho1": Key("any", REQUIRED, "[from, to]: the range of rho1 of every design"),
    "design_maps[].tolerance": Key("any", DEFAULT_MAP_TOLERANCE, "the boundaries' relative width (in "
                                   "[1e-12, 0.1])"),
    "design_maps[].boundaries": Key("boolean", True, "locate the boundaries between "
                                    "neighbouring designs that differ, by bisection"),
    "design_maps[].batches": Key("whole", "4", "jobs the designs (and the boundaries) are split "
                                 "into", 1, 1024, unit=JOBS),
    "design_maps[].digits": Key("whole", str(SWEEP_DIGITS), "decimal digits of the balls",
                                *PRECISION_RANGE, unit=DIGITS),
    "max_cusps": Key("section", None, "the maximum-cusp study over random and named geometries"),
    "max_cusps.seed": Key("whole", "1", "seed of the random geometries", 0, 2**31),
    "max_cusps.geometries": Key("whole", "8", "random geometries", 0, 10_000, unit="geometries"),
    "max_cusps.include": Key("geometries", [], "named geometries of the config to include"),
    "max_cusps.from": Key("any", "0.05", "lower end of the rho1 range"),
    "max_cusps.to": Key("any", "50", "upper end of the rho1 range"),
    "max_cusps.batches": Key("whole", "2", "jobs of the study", 1, 256, unit=JOBS),
    "max_cusps.digits": Key("whole", str(SWEEP_DIGITS), "decimal digits of the balls",
                            *PRECISION_RANGE, unit=DIGITS),
    "record": Key("section", None, "the record search: the design and slice with most cusps, "
                  "by a climb from the best of seeded random starts"),
    "record.seed": Key("whole", "1", "seed of the random starts and of the climb", 0, 2**31),
    "record.starts": Key("whole", "4", "random start designs", 0, 10_000, unit="designs"),
    "record.include": Key("geometries", [], "named geometries of the config, also starts"),
    "record.from": Key("any", "0.05", "lower end of the rho1 range"),
    "record.to": Key("any", "50", "upper end of the rho1 range"),
    "record.designs": Key("whole", "12", "designs tried in all (starts included): the "
                          "budget", 1, 100_000, unit="designs"),
    "record.minutes": Key("whole", "10", "wall-time cap of a batch job (a guard: the designs "
                          "budget is the deterministic one)", 1, 120, unit="minutes"),
    "record.slices": Key("whole", "12", "slices a start is looked at on", 1, 1000,
                         unit="slices per design"),
    "record.step": Key("positive", "0.05", "first step of the climb, in units of d1"),
    "record.batches": Key("whole", "1", "jobs of the search (each climbs from its own best "
                          "start)", 1, 64, unit=JOBS),
    "record.digits": Key("whole", str(SWEEP_DIGITS), "decimal digits of the balls",
                         *PRECISION_RANGE, unit=DIGITS),
    "job_server": Key("boolean", True, "run the short per-slice stage jobs of a local run "
                      "(resultant, factor, roots, backsub, cusps) in forks of one warm process "
                      "(python-flint and the package imported once): the same artifacts, less "
                      "start-up per job; false: every job in a process of its own"),
}
TOP_LEVEL_KEYS = tuple(k for k in CONTRACT if "." not in k and "[" not in k)
# keys accepted under an older name (the older name -> the key), said in the key's help
ALIASES = {"method": "route", "modes.config_resolution": "modes.cspace_resolution"}


def _section(name: str) -> dict[str, Key]:
    """The keys of a section (``curves``) or of a list's entries (``slices[]``)."""
    return {k[len(name) + 1:]: v for k, v in CONTRACT.items() if k.startswith(name + ".")}


def _default(key: str) -> object:
    return CONTRACT[key].default


# --- the kinds: how a key's value is read (the key named in every error) ----------------------

def _boolean(value: object, key: str, spec: Key, ctx) -> bool:
    """true or false (``--config key=true`` gives the text ``true``: Snakemake reads only
    ``True`` and ``False`` as booleans there)."""
    if isinstance(value, str) and value.strip().lower() in ("true", "false"):
        value = value.strip().lower() == "true"
    if not isinstance(value, bool):
        raise ConfigError(key, value, "must be true or false")
    return value


def _choice(value: object, key: str, spec: Key, ctx) -> str | None:
    if value is None and spec.default is None:       # an optional choice not made
        return None
    if value not in spec.choices:
        raise ConfigError(key, value, f"must be one of {', '.join(spec.choices)}")
    return value


def _geometry(value: object, key: str, spec: Key, ctx) -> str:
    if not isinstance(value, str) or value not in ctx:
        raise ConfigError(key, value, f"names no geometry (defined: {', '.join(ctx)})")
    return value


def _geometry_names(value: object, key: str, spec: Key, ctx) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise ConfigError(key, value, "must be a list of geometry names")
    return tuple(_geometry(name, f"{key}[{j}]", spec, ctx) for j, name in enumerate(value))


def _rho1s(value: object, key: str, spec: Key, ctx) -> list[Fraction]:
    if not isinstance(value, list) or not value:
        raise ConfigError(key, value, "must be a non-empty list of rho1 values")
    return [slice_rho1(v, f"{key}[{j}]") for j, v in enumerate(value)]


def _label(value: object, key: str, spec: Key, ctx) -> str:
    label = str(value)
    if not label.isalpha() or not label.isupper():
        raise ConfigError(key, value, "must be a cusp label (A, B, ...) of the slice's "
                          "cusps.csv")
    return label


def _positive(value: object, key: str, spec: Key, ctx) -> Fraction:
    x = parse_decimal(value, key)
    if x <= 0:
        raise ConfigError(key, value, "must be positive")
    return x


def _auto_gap(value: object, key: str, spec: Key, ctx) -> Fraction | None:
    if str(value).strip() == AUTO:
        return None
    x = parse_decimal(value, key)
    if x <= 0:
        raise ConfigError(key, value, "must be a positive gap (a length of the joint plane), or "
                          f"{AUTO} to follow the slice's size")
    return x


def _auto_box(value: object, key: str, spec: Key, ctx):
    if isinstance(value, str) and value.strip() == AUTO:
        return None
    if not isinstance(value, list) or len(value) != 4:
        raise ConfigError(key, value, "must be [rho2_min, rho2_max, rho3_min, rho3_max], or "
                          f"{AUTO} for the range the slice reaches")
    box = tuple(parse_decimal(x, f"{key}[{i}]") for i, x in enumerate(value))
    if not (0 <= box[0] < box[1] and 0 <= box[2] < box[3]):
        raise ConfigError(key, value, "must give 0 <= min < max for rho2 and rho3")
    return box


def _range(value: object, key: str, spec: Key, ctx):
    if not isinstance(value, Mapping) or set(value) != {"from", "to", "step"}:
        raise ConfigError(key, value, "must be {from: NUMBER, to: NUMBER, step: NUMBER}")
    return rho1_interval(value["from"], value["to"], value["step"],
                         tuple(f"{key}.{k}" for k in ("from", "to", "step")))


KINDS: dict[str, Callable] = {
    "whole": lambda value, key, spec, ctx: whole_number(value, key, spec.lo, spec.hi, spec.unit),
    "boolean": _boolean, "choice": _choice, "geometry": _geometry,
    "geometries": _geometry_names, "rho1": lambda value, key, spec, ctx: slice_rho1(value, key),
    "rho1s": _rho1s, "name": lambda value, key, spec, ctx: geometry_name(value, key),
    "label": _label, "positive": _positive, "auto_gap": _auto_gap,
    "auto_box": _auto_box, "range": _range,
    "limits": lambda value, key, spec, ctx: stroke_limits(value, key),
    "any": lambda value, key, spec, ctx: value,
}


ABSENT = object()           # a key the config does not give


def read(key: str, value: object = ABSENT, where: str | None = None, ctx: Mapping = ()) -> object:
    """The value of config key ``key`` (of the contract; ``where``: the key as the user wrote
    it, ``sweeps[2].digits``) read by its kind: its default when the key is not given (a whole
    number's also when it is given empty).

    >>> read("precision_digits", "300"), read("curves.tolerance", "auto"), read("sweep_batches")
    (300, None, 4)
    """
    spec = CONTRACT[key]
    if value is ABSENT or (value is None and spec.kind == "whole"):
        value = spec.default
    return KINDS[spec.kind](value, where or key, spec, ctx)


def _read_mapping(entry: Mapping, name: str, key: str, ctx: Mapping,
                  spelled: Mapping = {}) -> dict:
    """Every key of a section or list entry read by its kind (defaults for those not given;
    ``spelled``: the older names used, for the errors)."""
    return {k: read(f"{name}.{k}", entry.get(k, ABSENT),
                    spelled.get(f"{name}.{k}", f"{key}.{k}"), ctx)
            for k, spec in _section(name).items() if k in entry or spec.default is not REQUIRED}


class _AtSlice:
    """What names a slice (``geometry``, ``rho1``) has its folder's text of ``rho1``."""

    @property
    def rho1_text(self) -> str:
        return canonical_decimal(self.rho1)


@dataclass(frozen=True)
class Slice(_AtSlice):
    """A slice of the joint space: a geometry and a value of ``rho1``."""

    geometry: str
    rho1: Fraction


@dataclass(frozen=True)
class Sweep:
    """A sweep of ``rho1`` over ``from, from + step, ..., <= to`` for one geometry."""

    geometry: str
    start: Fraction
    stop: Fraction
    step: Fraction
    digits: int = SWEEP_DIGITS

    @property
    def count(self) -> int:
        return int((self.stop - self.start) // self.step) + 1


@dataclass(frozen=True)
class Trajectory(_AtSlice):
    """A loop of the joint slice around a cusp (named as in the slice's ``cusps.csv``)."""

    geometry: str
    rho1: Fraction
    cusp: str
    radius: Fraction
    contrast: bool = True


@dataclass(frozen=True)
class Connect(_AtSlice):
    """A joint point whose assembly modes are to be joined (``connect`` entry)."""

    geometry: str
    rho1: Fraction
    rho2: Fraction
    rho3: Fraction
    limits: Limits | None = None
    motion: str = MOTIONS[0]

    def as_json(self) -> dict:
        """The point as the connect stage reads it (exact text)."""
        return {"rho2": canonical_decimal(self.rho2), "rho3": canonical_decimal(self.rho3),
                "limits": None if self.limits is None else
                [canonical_decimal(self.limits.lo), canonical_decimal(self.limits.hi)],
                "motion": self.motion}


@dataclass(frozen=True)
class JointLimitsEntry:
    """A design question of the ``joint_limits`` list: the largest singularity-free cube or box
    about ``point``, or (``point`` None) the widest common stroke within ``[start, stop]``."""

    geometry: str
    shape: str                                   # cube, box or common
    point: tuple[Fraction, Fraction, Fraction] | None
    start: Fraction | None
    stop: Fraction | None
    tolerance: Fraction

    def as_json(self) -> dict:
        """The entry as the joint_limits stage reads it (exact text)."""
        text = lambda x: None if x is None else canonical_decimal(x)      # noqa: E731
        return {"shape": self.shape, "point": None if self.point is None else
                [text(x) for x in self.point], "from": text(self.start),
                "to": text(self.stop), "tolerance": text(self.tolerance)}


@dataclass(frozen=True)
class DesignMapEntry:
    """A ``design_maps`` entry: the map (:class:`DesignMap`, checked), the name of its base
    geometry in the config, and the jobs its designs and boundaries are split into."""

    map: DesignMap
    geometry: str
    batches: int

    @property
    def name(self) -> str:
        return self.map.name


@dataclass(frozen=True)
class ConjectureStudy:
    """The conjecture study: every factor of the resultant on seeded random geometry-slice
    pairs (``geometries`` geometries with ``slices`` slices each)."""

    seed: int
    geometries: int
    slices: int
    batches: int
    digits: int


@dataclass(frozen=True)
class MaxCuspsStudy:
    """The maximum-cusp study: seeded random geometries plus named ones of the config, each
    visited on every count interval of ``rho1`` in ``[start, stop]``."""

    seed: int
    geometries: int
    include: tuple[str, ...]
    start: Fraction
    stop: Fraction
    batches: int
    digits: int


@dataclass(frozen=True)
class RecordStudy:
    """The record search: seeded random starts plus named ones, a climb from the best of each
    batch, within a budget of designs and a wall-time cap per batch."""

    seed: int
    starts: int
    include: tuple[str, ...]
    start: Fraction
    stop: Fraction
    designs: int
    minutes: int
    slices: int
    step: Fraction
    batches: int
    digits: int


@dataclass(frozen=True)
class RangeProof:
    """The completeness proof over ``[start, stop]`` of ``rho1`` for one geometry."""

    geometry: str
    start: Fraction
    stop: Fraction
    digits: int = SWEEP_DIGITS


@dataclass
class Settings:
    geometries: dict[str, Geometry]
    slices: list[Slice]
    precision_digits: int = DEFAULT_DIGITS
    route: str = METHODS[0]
    raw_geometries: dict[str, dict[str, str]] = field(default_factory=dict)
    curve_tolerance: Fraction | None = None      # None: the curves stage's default
    modes_box: tuple[Fraction, Fraction, Fraction, Fraction] | None = None   # None: the reach
    modes_resolution: int = int(CONTRACT["modes.resolution"].default)
    cspace_resolution: int = int(CONTRACT["modes.cspace_resolution"].default)
    sweeps: list[Sweep] = field(default_factory=list)
    sweep_batches: int = int(CONTRACT["sweep_batches"].default)
    completeness: list[RangeProof] = field(default_factory=list)
    trajectories: list[Trajectory] = field(default_factory=list)
    connect: list[Connect] = field(default_factory=list)
    joint_limits: list[JointLimitsEntry] = field(default_factory=list)
    design_maps: list[DesignMapEntry] = field(default_factory=list)
    panels: dict[str, list[Fraction]] = field(default_factory=dict)
    conjecture: ConjectureStudy | None = None
    max_cusps: MaxCuspsStudy | None = None
    record: RecordStudy | None = None
    job_server: bool = True

    def modes_json(self) -> str:
        """The raster settings as JSON text, for a rule's params."""
        box = AUTO if self.modes_box is None else [str(x) for x in self.modes_box]
        # the modes stage's parameter keeps its name (its sidecars record it)
        return json.dumps({"box": box,
                           "resolution": self.modes_resolution,
                           "config_resolution": self.cspace_resolution})

    def geometry_json(self, name: str) -> str:
        """A geometry as JSON of its exact decimal text, for a rule's params."""
        return json.dumps({"name": name, **self.raw_geometries[name]}, sort_keys=True)


def _entries(cfg: Mapping, name: str, kind: str, what: str, geometries: Mapping):
    """The entries of the list ``cfg[name]`` (slices, sweeps, ...), each checked for its shape
    and its keys (those of ``name[]`` in the contract), then read by their kinds; yields
    ``(key, entry read)``."""
    keys = _section(f"{name}[]")
    required = tuple(k for k, spec in keys.items() if spec.default is REQUIRED)
    items = cfg.get(name) or []
    if not isinstance(items, list):
        raise ConfigError(name, items, f"must be a list of {what}")
    for i, e in enumerate(items):
        key = f"{name}[{i}]"
        if not isinstance(e, Mapping):
            raise ConfigError(key, e, f"must be a mapping {what}")
        _known_keys(e, key, tuple(keys), f"a {kind} key")
        missing = [k for k in required if k not in e]
        if missing:
            both = "both " if len(required) == 2 else ""
            raise ConfigError(key, dict(e), f"needs {both}{' and '.join(required)}")
        yield key, _read_mapping(e, f"{name}[]", key, geometries)


def _subsection(cfg: Mapping, name: str, ctx: Mapping, spelled: Mapping = {}) -> dict | None:
    """A section of the config (``curves``, ``conjecture``) read by its keys' kinds; None
    when it is optional and not given."""
    if name not in cfg and CONTRACT[name].default is None:
        return None
    sub = cfg.get(name) or {}
    keys = tuple(_section(name))
    if not isinstance(sub, Mapping):
        raise ConfigError(name, sub, f"must be a mapping with keys {', '.join(keys)}")
    _known_keys(sub, name, keys, f"a key of {name}")
    return _read_mapping(sub, name, name, ctx, spelled)


def _known_keys(entry: Mapping, key: str, allowed: tuple[str, ...], what: str) -> None:
    """Refuse a key of the config entry ``key`` that is not one of ``allowed`` (a typo such as
    ``rho_1``), saying which keys are."""
    for k in entry:
        if k not in allowed:
            raise ConfigError(f"{key}.{k}", entry[k], f"is not {what} (expected "
                              f"{', '.join(allowed)})")


def _aliases(cfg: Mapping, spelled: dict) -> dict:
    """The config with keys of an older name under their name (:data:`ALIASES`); both given is
    refused. ``spelled`` receives ``key -> the older name used`` (errors name what was
    written)."""
    cfg = dict(cfg)
    for old, new in ALIASES.items():
        (*path, o), (*_, n) = old.split("."), new.split(".")
        holder = cfg
        for part in path:
            holder = holder.get(part) if isinstance(holder, Mapping) else None
        if not isinstance(holder, Mapping) or o not in holder:
            continue
        if n in holder:
            raise ConfigError(old, holder[o], f"and {new} are one key (its older name): give "
                              f"only {new}")
        fixed = {(n if k == o else k): v for k, v in holder.items()}
        spelled[new] = old
        if path:
            cfg[path[0]] = fixed
        else:
            cfg = fixed
    return cfg


def settings(cfg: Mapping, extra_keys: Iterable[str] = ()) -> Settings:
    """Check a config (numbers as text) and return its exact settings: every key read by its
    kind (:data:`CONTRACT`), then what ties keys together.

    ``extra_keys`` are further top-level keys allowed (used by other stages of the workflow).
    Raises :class:`ConfigError` naming the key at fault.
    """
    spelled: dict[str, str] = {}
    cfg = _aliases(cfg, spelled)
    allowed = set(TOP_LEVEL_KEYS) | set(extra_keys)
    for k in cfg:
        if k not in allowed:
            raise ConfigError(k, cfg[k], f"is not a config key (known keys: "
                              f"{', '.join(sorted(allowed))})")
    geometries, raw = _geometries(cfg)
    raw_slices = cfg.get("slices") or []
    if isinstance(raw_slices, list) and len(raw_slices) > MAX_SLICES:
        raise ConfigError("slices", f"<a list of {len(raw_slices)} slices>",
                          f"lists more than {MAX_SLICES} slices; each is a chain of ~10 jobs. "
                          "For many values of rho1 use sweeps: (certified slices in a few "
                          "batch jobs, with the exact critical values)")
    found: dict[Slice, None] = {}          # insertion-ordered set: linear, not quadratic
    for _, s in _entries(cfg, "slices", "slice", "{geometry: NAME, rho1: NUMBER}", geometries):
        found.setdefault(Slice(s["geometry"], s["rho1"]))
    route = read("route", cfg.get("route", ABSENT), spelled.get("route"))
    curves = _subsection(cfg, "curves", geometries)
    modes = _subsection(cfg, "modes", geometries, spelled)
    return Settings(
        geometries=geometries, slices=list(found),
        precision_digits=read("precision_digits", cfg.get("precision_digits", ABSENT)),
        route=route, raw_geometries=raw, curve_tolerance=curves["tolerance"],
        modes_box=modes["box"], modes_resolution=modes["resolution"],
        cspace_resolution=modes["cspace_resolution"],
        sweeps=_sweeps(cfg, geometries),
        sweep_batches=read("sweep_batches", cfg.get("sweep_batches", ABSENT)),
        completeness=_completeness(cfg, geometries),
        trajectories=[Trajectory(**t) for _, t in _entries(
            cfg, "trajectories", "trajectory", "{geometry, rho1, cusp, radius}", geometries)],
        connect=_connect(cfg, geometries), joint_limits=read_joint_limits(cfg, geometries),
        design_maps=read_design_maps(cfg, geometries),
        panels=_panels(cfg, geometries),
        conjecture=_conjecture(cfg, geometries), max_cusps=_max_cusps(cfg, geometries),
        record=_record(cfg, geometries),
        job_server=read("job_server", cfg.get("job_server", ABSENT)))


def _geometries(cfg: Mapping) -> tuple[dict[str, Geometry], dict[str, dict[str, str]]]:
    geos = cfg.get("geometries") or {}
    if not isinstance(geos, Mapping) or not geos:
        raise ConfigError("geometries", geos, "must map geometry names to their parameters")
    geometries: dict[str, Geometry] = {}
    raw: dict[str, dict[str, str]] = {}
    for name, values in geos.items():
        geometry_name(name)
        if not isinstance(values, Mapping):
            raise ConfigError(f"geometries.{name}", values, "must map A2x, A3x, A3y, d1, d2, d3 "
                              "to numbers")
        geometries[name] = Geometry.from_text(name, values)
        raw[name] = {k: str(values[k]).strip() for k in values}
    return geometries, raw


def _conjecture(cfg: Mapping, geometries: Mapping) -> ConjectureStudy | None:
    c = _subsection(cfg, "conjecture", geometries)
    return None if c is None else ConjectureStudy(**c)


def _max_cusps(cfg: Mapping, geometries: Mapping) -> MaxCuspsStudy | None:
    c = _subsection(cfg, "max_cusps", geometries)
    if c is None:
        return None
    start, stop = rho1_interval(c.pop("from"), c.pop("to"),
                                keys=("max_cusps.from", "max_cusps.to", ""))
    if c["geometries"] == 0 and not c["include"]:
        raise ConfigError("max_cusps.geometries", cfg["max_cusps"].get("geometries", "0"),
                          "is 0 and include is empty: the study would visit no geometry")
    return MaxCuspsStudy(start=start, stop=stop, **c)


def _record(cfg: Mapping, geometries: Mapping) -> RecordStudy | None:
    c = _subsection(cfg, "record", geometries)
    if c is None:
        return None
    start, stop = rho1_interval(c.pop("from"), c.pop("to"),
                                keys=("record.from", "record.to", ""))
    pool = c["starts"] + len(c["include"])
    if pool == 0:
        raise ConfigError("record.starts", cfg["record"].get("starts", "0"),
                          "is 0 and include is empty: the search would have no start")
    if c["batches"] > pool:
        raise ConfigError("record.batches", cfg["record"].get("batches"),
                          f"is more than the {pool} start(s): each batch climbs from its own")
    if c["designs"] < pool:
        raise ConfigError("record.designs", cfg["record"].get("designs", c["designs"]),
                          f"is below the {pool} start(s) (starts plus include): the budget "
                          "counts every design tried, starts included")
    if c["step"] > Fraction(1, 4):
        raise ConfigError("record.step", cfg["record"].get("step"), "must be at most 0.25 "
                          "(a step of d1/4 already leaves the start's neighbourhood)")
    return RecordStudy(start=start, stop=stop, **c)


def _panels(cfg: Mapping, geometries: Mapping) -> dict[str, list[Fraction]]:
    """``panels: [{geometry: NAME, rho1: [values]}]``: one figure of small multiples each."""
    out: dict[str, list[Fraction]] = {}
    for key, pn in _entries(cfg, "panels", "panel", "{geometry: NAME, rho1: [values]}",
                            geometries):
        if pn["geometry"] in out:
            raise ConfigError(f"{key}.geometry", pn["geometry"], "has a panel already")
        out[pn["geometry"]] = pn["rho1"]
    return out


def _connect(cfg: Mapping, geometries: Mapping) -> list[Connect]:
    out: list[Connect] = []
    for key, e in _entries(cfg, "connect", "connect", "{geometry, rho1, rho2, rho3, limits, "
                           "motion}", geometries):
        rho = joint_point(e["rho1"], e["rho2"], e["rho3"], e["limits"], e["motion"], key)
        c = Connect(e["geometry"], *rho, e["limits"], e["motion"])
        if c in out:
            raise ConfigError(key, dict(_raw_entry(cfg, "connect", key)),
                              f"repeats connect[{out.index(c)}]")
        out.append(c)
    return out


def read_joint_limits(cfg: Mapping, geometries: Mapping) -> list[JointLimitsEntry]:
    """The ``joint_limits`` entries of ``cfg`` (geometry names: those of ``geometries``),
    checked: a point of positive leg lengths (a cube, a box) or ``stroke: common`` with an
    optional ``[from, to]``, a tolerance in ``[1e-12, 0.1]``, no entry twice."""
    out: list[JointLimitsEntry] = []
    for key, e in _entries(cfg, "joint_limits", "joint limits", "{geometry, rho1, rho2, rho3, "
                           "shape} or {geometry, stroke: common}", geometries):
        given = [k for k in ("rho1", "rho2", "rho3") if e.get(k) is not None]
        if e.get("stroke") == "common":
            if given or "shape" in _raw_entry(cfg, "joint_limits", key):
                raise ConfigError(key, dict(_raw_entry(cfg, "joint_limits", key)),
                                  "asks for the common stroke: it takes no point and no shape "
                                  "(give either stroke: common or rho1, rho2, rho3)")
            start = None if e.get("from") is None else leg_length(e["from"], f"{key}.from",
                                                                    allow_zero=True)
            stop = None if e.get("to") is None else leg_length(e["to"], f"{key}.to")
            if start is not None and stop is not None and start >= stop:
                raise ConfigError(f"{key}.to", e["to"], f"must be above the stroke's lower end "
                                  f"({e['from']})")
            entry = JointLimitsEntry(e["geometry"], "common", None, start, stop, e["tolerance"])
        else:
            if len(given) != 3:
                raise ConfigError(key, dict(_raw_entry(cfg, "joint_limits", key)),
                                  "needs rho1, rho2 and rho3 (the point of a cube or a box), "
                                  "or stroke: common")
            for k in ("from", "to"):
                if e.get(k) is not None:
                    raise ConfigError(f"{key}.{k}", e[k], "bounds a common stroke only (stroke: "
                                      "common)")
            point = tuple(leg_length(e[k], f"{key}.{k}") for k in ("rho1", "rho2", "rho3"))
            entry = JointLimitsEntry(e["geometry"], e["shape"], point, None, None,
                                     e["tolerance"])
        # the library's range, checked on the entry's exact text
        tolerance_argument(canonical_decimal(entry.tolerance), f"{key}.tolerance")
        if entry in out:
            raise ConfigError(key, dict(_raw_entry(cfg, "joint_limits", key)),
                              f"repeats joint_limits[{out.index(entry)}]")
        out.append(entry)
    return out


def read_design_maps(cfg: Mapping, geometries: Mapping) -> list[DesignMapEntry]:
    """The ``design_maps`` entries of ``cfg``, checked: a name of its own, one or two varied
    design parameters ``{PARAM: [from, to, count]}`` (:func:`design_axes`), a range
    ``[from, to]`` of rho1, a tolerance in ``[1e-12, 0.1]``."""
    out: list[DesignMapEntry] = []
    for key, e in _entries(cfg, "design_maps", "design map", "{name, geometry, vary: {PARAM: "
                           "[from, to, count]}, rho1: [from, to]}", geometries):
        if any(o.name == e["name"] for o in out):
            raise ConfigError(f"{key}.name", e["name"], "names another map already (each map "
                              "is the folder results/design/NAME/)")
        m = design_map_argument(e["name"], geometries[e["geometry"]], e["vary"], e["rho1"],
                                e["tolerance"], e["boundaries"], e["digits"], key)
        out.append(DesignMapEntry(m, e["geometry"], e["batches"]))
    return out


def _raw_entry(cfg: Mapping, name: str, key: str) -> Mapping:
    """The entry ``key`` (``connect[3]``) of the list ``name`` as the user wrote it."""
    return cfg[name][int(key[len(name) + 1:-1])]


def _sweeps(cfg: Mapping, geometries: Mapping) -> list[Sweep]:
    out: list[Sweep] = []
    for key, sw in _entries(cfg, "sweeps", "sweep", "{geometry, rho1: {from, to, step}}",
                            geometries):
        s = Sweep(sw["geometry"], *sw["rho1"], sw["digits"])
        if any(o.geometry == s.geometry for o in out):
            raise ConfigError(f"{key}.geometry", s.geometry, "has a sweep already (one sweep "
                              "per geometry: widen its range instead)")
        out.append(s)
    return out


def _completeness(cfg: Mapping, geometries: Mapping) -> list[RangeProof]:
    sweeps = {sw.get("geometry") for sw in (cfg.get("sweeps") or []) if isinstance(sw, Mapping)}
    out: list[RangeProof] = []
    for key, e in _entries(cfg, "completeness", "completeness", "{geometry, from, to}",
                           geometries):
        start, stop = rho1_interval(e["from"], e["to"], keys=(f"{key}.from", f"{key}.to", ""))
        if e["geometry"] in sweeps:
            raise ConfigError(f"{key}.geometry", e["geometry"], "has a sweep, which proves "
                              "completeness over its own range: drop this entry or widen the "
                              "sweep")
        if any(o.geometry == e["geometry"] for o in out):
            raise ConfigError(f"{key}.geometry", e["geometry"], "has a range already (one per "
                              "geometry: widen it instead)")
        out.append(RangeProof(e["geometry"], start, stop, e["digits"]))
    return out


WORKFLOW_CONFIG = Path("config") / "config.yaml"


def check_config_files(paths: Iterable[str | Path], workflow_config: str | Path | None =
                       WORKFLOW_CONFIG, results: str | Path = RESULTS) -> Settings:
    """Check config files as a run with ``--configfile`` would (the workflow's own config first,
    then ``paths``), names of files and lines included, and against the results already in
    ``results/``. Snakemake reads ``--configfile`` files itself before the workflow starts, and
    its messages for a missing, empty or broken file do not always name the file or the line;
    ``python -m rpr3alg check-config FILE`` does. The working directory (the folder of
    ``results``) must be writable (:func:`check_writable`)."""
    files = [Path(workflow_config)] if workflow_config and Path(workflow_config).exists() else []
    st = settings(load_config(files + [Path(p) for p in paths]))
    check_results_geometries(st, results)
    check_writable(Path(results).parent)
    return st

"""The config contract: geometries, slices, precision, route; read as decimal text.

YAML numbers are kept as the text the user wrote (a loader whose int and float constructors
return the scalar's text), so ``14.98`` becomes ``Fraction(749, 50)`` exactly and ``17``,
``17.0`` and ``"17.00"`` name one slice, written ``17`` in paths.

>>> s = settings({"geometries": {"paper": {"A2x": "15.91", "A3x": "0", "A3y": "10",
...               "d1": "17.04", "d2": "16.54", "d3": "20.84"}},
...               "slices": [{"geometry": "paper", "rho1": "17.0"}]})
>>> [(sl.geometry, sl.rho1_text) for sl in s.slices]
[('paper', '17')]
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from ..core.checks import (DEFAULT_DIGITS, MAX_NAME_LENGTH, MAX_RHO1_TEXT,  # noqa: F401
                           MAX_SWEEP_SLICES, METHODS, MOTIONS, PRECISION_RANGE,
                           RESERVED_GEOMETRY_NAMES, SWEEP_DIGITS, Limits, geometry_name,
                           joint_point, rho1_interval, slice_rho1, stroke_limits, whole_number)
from ..core.errors import ConfigError, ConfigFileError, WriteError
from ..core.exact import canonical_decimal, parse_decimal
from ..core.geometry import Geometry

AUTO = "auto"               # a default derived from the slice's geometry by its stage
REQUIRED = object()         # a key without default
MAX_SLICES = 5_000          # listed slices (each a chain of jobs); sweeps take more


@dataclass(frozen=True)
class Key:
    """One key of the config contract: its default (as the text a user would write), its range
    or choices, and what it means. ``a.b`` is a key of the section ``a``; ``a[].b`` a key of
    every entry of the list ``a``."""

    default: object
    help: str
    lo: int | None = None
    hi: int | None = None
    choices: tuple[str, ...] | None = None


# The one config contract: every key, its default and its range, in one place. The validator
# (settings) reads it; README and docs describe it; `auto` defaults are derived by the stage.
CONTRACT: dict[str, Key] = {
    "geometries": Key(REQUIRED, "geometry name -> {A2x, A3x, A3y, d1, d2, d3}, decimal text"),
    "slices": Key([], "slices to analyse: [{geometry, rho1}]"),
    "slices[].geometry": Key(REQUIRED, "a geometry name"),
    "slices[].rho1": Key(REQUIRED, "the leg length rho1 of the slice"),
    "precision_digits": Key(str(DEFAULT_DIGITS), "decimal digits of the certified balls",
                            *PRECISION_RANGE),
    "method": Key(METHODS[0], "the route: McAree's condition (paper) or the kernel's tangency "
                  "(kernel); the same Q", choices=METHODS),
    "curves": Key({}, "the traced singular curves"),
    "curves.tolerance": Key(AUTO, "largest gap along a traced curve in the joint plane, or auto "
                            "(1/1000 of the slice's size)"),
    "modes": Key({}, "the rasters of assembly modes"),
    "modes.box": Key(AUTO, "[rho2_min, rho2_max, rho3_min, rho3_max], or auto (the reach of "
                     "the slice)"),
    "modes.resolution": Key("201", "pixels per side of the joint raster", 11, 2001),
    "modes.config_resolution": Key("181", "pixels per side of the (alpha, theta1) raster",
                                   11, 2001),
    "sweeps": Key([], "certified sweeps over rho1: [{geometry, rho1: {from, to, step}}]"),
    "sweeps[].geometry": Key(REQUIRED, "a geometry name (one sweep per geometry)"),
    "sweeps[].rho1": Key(REQUIRED, "{from, to, step}: from, from + step, ..., <= to"),
    "sweeps[].digits": Key(str(SWEEP_DIGITS), "decimal digits of the sweep's balls",
                           *PRECISION_RANGE),
    "sweep_batches": Key("4", "jobs a sweep is split into", 1, 64),
    "completeness": Key([], "completeness proved over a range of rho1 without a sweep: "
                        "[{geometry, from, to}] (a sweep proves its own range)"),
    "completeness[].geometry": Key(REQUIRED, "a geometry name (one range per geometry)"),
    "completeness[].from": Key(REQUIRED, "the range's lowest rho1"),
    "completeness[].to": Key(REQUIRED, "the range's highest rho1"),
    "completeness[].digits": Key(str(SWEEP_DIGITS), "decimal digits of the exceptional values' "
                                 "balls", *PRECISION_RANGE),
    "trajectories": Key([], "loops around cusps: [{geometry, rho1, cusp, radius, contrast}]"),
    "trajectories[].geometry": Key(REQUIRED, "a geometry name"),
    "trajectories[].rho1": Key(REQUIRED, "a slice of the config's slices"),
    "trajectories[].cusp": Key(REQUIRED, "a cusp label (A, B, ...) of the slice's cusps.csv"),
    "trajectories[].radius": Key("0.5", "radius of the loop in the joint plane"),
    "trajectories[].contrast": Key(True, "also a loop of the same radius around no cusp"),
    "connect": Key([], "joint points whose assembly modes are joined without singularity, "
                   "within leg strokes: [{geometry, rho1, rho2, rho3, limits, motion}]"),
    "connect[].geometry": Key(REQUIRED, "a geometry name"),
    "connect[].rho1": Key(REQUIRED, "the point's rho1: a slice of the config's slices (the "
                          "results go to its folder)"),
    "connect[].rho2": Key(REQUIRED, "the point's rho2"),
    "connect[].rho3": Key(REQUIRED, "the point's rho3"),
    "connect[].limits": Key(None, "[rho_min, rho_max]: every leg stays inside during the "
                            "motion; the point strictly inside (none: no limits)"),
    "connect[].motion": Key(MOTIONS[0], "slice (rho1 fixed: the slice's torus) or joint (all "
                            "three legs move; needs limits with rho_min > 0)", choices=MOTIONS),
    "panels": Key([], "small multiples of slices: [{geometry, rho1: [values]}]"),
    "panels[].geometry": Key(REQUIRED, "a geometry name (one panel per geometry)"),
    "panels[].rho1": Key(REQUIRED, "the slices of the panel"),
    "conjecture": Key(None, "the conjecture study over random geometry-slice pairs"),
    "conjecture.seed": Key("1", "seed of the random pairs", 0, 2**31),
    "conjecture.geometries": Key("250", "random geometries", 1, 100_000),
    "conjecture.slices": Key("4", "random slices per geometry", 1, 1000),
    "conjecture.batches": Key("8", "jobs of the study", 1, 256),
    "conjecture.digits": Key(str(SWEEP_DIGITS), "decimal digits of the balls", *PRECISION_RANGE),
    "max_cusps": Key(None, "the maximum-cusp study over random and named geometries"),
    "max_cusps.seed": Key("1", "seed of the random geometries", 0, 2**31),
    "max_cusps.geometries": Key("8", "random geometries", 0, 10_000),
    "max_cusps.include": Key([], "named geometries of the config to include"),
    "max_cusps.from": Key("0.05", "lower end of the rho1 range"),
    "max_cusps.to": Key("50", "upper end of the rho1 range"),
    "max_cusps.batches": Key("2", "jobs of the study", 1, 256),
    "max_cusps.digits": Key(str(SWEEP_DIGITS), "decimal digits of the balls", *PRECISION_RANGE),
    "job_server": Key(True, "run the short per-slice stage jobs of a local run (resultant, "
                      "factor, roots, backsub, cusps) in forks of one warm process (python-flint "
                      "and the package imported once): the same artifacts, less start-up per "
                      "job; false: every job in a process of its own"),
}
TOP_LEVEL_KEYS = tuple(k for k in CONTRACT if "." not in k and "[" not in k)


def _section(name: str) -> dict[str, object]:
    """The keys of a section (``curves``) or of a list's entries (``slices[]``) with their
    defaults."""
    return {k[len(name) + 1:]: v.default for k, v in CONTRACT.items()
            if k.startswith(name + ".")}


def _default(key: str) -> object:
    return CONTRACT[key].default


class _TextLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """SafeLoader (libyaml's when there is one: a hundred times faster on long files) that keeps
    numbers as their text and refuses a key given twice."""

    def construct_mapping(self, node, deep=False):
        seen: dict = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                continue                     # the base class reports unhashable keys
            if key in seen:
                raise ConfigFileError(self.name, f"defines the key {key!r} twice (first on "
                                      f"line {seen[key] + 1}); YAML would keep only the last "
                                      "silently: give it once", line=key_node.start_mark.line + 1)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


_NOT_JSON = object()


def _json_as_text(text: str, path: str | Path):
    """A JSON config (as Snakemake tries first), numbers kept as text; :data:`_NOT_JSON` when
    the text is not JSON (then it is read as YAML)."""
    def pairs(items):
        out: dict = {}
        for k, v in items:
            if k in out:
                raise ConfigFileError(path, f"defines the key {k!r} twice; JSON readers would "
                                      "keep only the last silently: give it once")
            out[k] = v
        return out
    try:
        return json.loads(text, parse_float=str, parse_int=str, object_pairs_hook=pairs,
                          parse_constant=lambda c: c)
    except ValueError:
        return _NOT_JSON


def _as_text(loader: yaml.SafeLoader, node: yaml.Node) -> str:
    return loader.construct_scalar(node)


_TextLoader.add_constructor("tag:yaml.org,2002:float", _as_text)
_TextLoader.add_constructor("tag:yaml.org,2002:int", _as_text)


def load_text_yaml(path: str | Path) -> dict:
    """Load a YAML (or JSON) config file, numbers kept as text.

    Raises :class:`ConfigFileError` naming the file (and the line) when it is missing, empty,
    not YAML, not a mapping, or defines a key twice.
    """
    p = Path(path)
    if not p.exists():
        raise ConfigFileError(path, "does not exist (check the path given to --configfile)")
    if p.is_dir():
        raise ConfigFileError(path, "is a directory, not a config file")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigFileError(path, f"is not UTF-8 text ({exc.reason} at byte {exc.start})") \
            from None
    except OSError as exc:
        raise ConfigFileError(path, f"cannot be read ({exc.strerror})") from None
    try:
        data = _json_as_text(text, path)
        if data is _NOT_JSON:
            loader = _TextLoader(text)
            loader.name = str(path)
            try:
                data = loader.get_single_data()
            finally:
                loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        what = " ".join(x for x in (exc.context, exc.problem) if x)
        raise ConfigFileError(path, f"is not valid YAML: {what}",
                              line=mark.line + 1 if mark else None,
                              column=mark.column + 1 if mark else None) from None
    except yaml.YAMLError as exc:
        raise ConfigFileError(path, f"is not valid YAML: {exc}") from None
    if data is None:
        raise ConfigFileError(path, "is empty: a config file maps keys (geometries, slices, "
                              "...) to values; see config/config.yaml")
    if not isinstance(data, dict):
        raise ConfigFileError(path, f"holds a {type(data).__name__}, not a mapping of config "
                              "keys (geometries, slices, ...)")
    return data


def merge(base: dict, update: Mapping) -> dict:
    """Snakemake's merge rule: mappings merge recursively, anything else (lists) is replaced."""
    out = dict(base)
    for k, v in update.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = merge(dict(out[k]), v)
        else:
            out[k] = v
    return out


def load_config(paths: Iterable[str | Path], overrides: Mapping | None = None,
                origins: dict[str, int] | None = None) -> dict:
    """Merge config files in order (later ones win), then ``overrides``. ``origins``, when
    given, receives for each top-level key the index of the file that set it last (the
    overrides: the number of files), for :func:`given_with_slices`."""
    cfg: dict = {}
    layers = [load_text_yaml(p) for p in paths]
    if overrides:
        layers.append({k: _textify(v) for k, v in overrides.items()})
    for k, layer in enumerate(layers):
        cfg = merge(cfg, layer)
        if origins is not None:
            origins.update({key: k for key in layer})
    return cfg


def given_with_slices(origins: Mapping[str, int], key: str) -> bool:
    """Whether the list ``key`` (``connect``) was given by the config file that gives the
    slices, or by a later one (``origins``: from :func:`load_config`). Then its entries are the
    study's own and each runs, its slice listed or not (a ``connect`` entry needs only its
    slice's curve); inherited from an earlier file (the workflow's own config, under a study
    file that lists its own slices) they run at the listed slices only, so that a study runs
    what it lists."""
    return origins.get(key, -1) >= origins.get("slices", -1)


def _textify(v: Any) -> Any:
    """Values given on the command line (``--config``) arrive parsed; bring numbers to text."""
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, Mapping):
        return {k: _textify(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_textify(x) for x in v]
    return v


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
    method: str = METHODS[0]
    raw_geometries: dict[str, dict[str, str]] = field(default_factory=dict)
    curve_tolerance: Fraction | None = None      # None: the curves stage's default
    modes_box: tuple[Fraction, Fraction, Fraction, Fraction] | None = None   # None: the reach
    modes_resolution: int = int(CONTRACT["modes.resolution"].default)
    config_resolution: int = int(CONTRACT["modes.config_resolution"].default)
    sweeps: list[Sweep] = field(default_factory=list)
    sweep_batches: int = int(CONTRACT["sweep_batches"].default)
    completeness: list[RangeProof] = field(default_factory=list)
    trajectories: list[Trajectory] = field(default_factory=list)
    connect: list[Connect] = field(default_factory=list)
    panels: dict[str, list[Fraction]] = field(default_factory=dict)
    conjecture: ConjectureStudy | None = None
    max_cusps: MaxCuspsStudy | None = None
    job_server: bool = True

    def modes_json(self) -> str:
        """The raster settings as JSON text, for a rule's params."""
        box = AUTO if self.modes_box is None else [str(x) for x in self.modes_box]
        return json.dumps({"box": box,
                           "resolution": self.modes_resolution,
                           "config_resolution": self.config_resolution})

    def geometry_json(self, name: str) -> str:
        """A geometry as JSON of its exact decimal text, for a rule's params."""
        return json.dumps({"name": name, **self.raw_geometries[name]}, sort_keys=True)


def _entries(cfg: Mapping, name: str, kind: str, what: str, geometries: Mapping):
    """The entries of the list ``cfg[name]`` (slices, sweeps, ...), each checked for its shape,
    its keys (those of ``name[]`` in the contract) and the geometry it names; yields
    ``(key, entry)``."""
    keys = _section(f"{name}[]")
    allowed = tuple(keys)
    required = tuple(k for k, d in keys.items() if d is REQUIRED)
    items = cfg.get(name) or []
    if not isinstance(items, list):
        raise ConfigError(name, items, f"must be a list of {what}")
    for i, e in enumerate(items):
        key = f"{name}[{i}]"
        if not isinstance(e, Mapping):
            raise ConfigError(key, e, f"must be a mapping {what}")
        _known_keys(e, key, allowed, f"a {kind} key")
        missing = [k for k in required if k not in e]
        if missing:
            both = "both " if len(required) == 2 else ""
            raise ConfigError(key, dict(e), f"needs {both}{' and '.join(required)}")
        if not isinstance(e["geometry"], str) or e["geometry"] not in geometries:
            raise ConfigError(f"{key}.geometry", e["geometry"],
                              f"names no geometry (defined: {', '.join(geometries)})")
        yield key, e


def _int_setting(value: object, key: str, contract_key: str | None = None) -> int:
    """A whole number of the config, checked against the range of its contract key
    (``contract_key``, default ``key``; ``sweeps[].digits`` for ``sweeps[2].digits``)."""
    c = CONTRACT[contract_key or key]
    return whole_number(c.default if value is None else value, key, c.lo, c.hi)


def settings(cfg: Mapping, extra_keys: Iterable[str] = ()) -> Settings:
    """Check a config (numbers as text) and return its exact settings.

    ``extra_keys`` are further top-level keys allowed (used by other stages of the workflow).
    Raises :class:`ConfigError` naming the key at fault.
    """
    allowed = set(TOP_LEVEL_KEYS) | set(extra_keys)
    for k in cfg:
        if k not in allowed:
            raise ConfigError(k, cfg[k], f"is not a config key (known keys: {', '.join(sorted(allowed))})")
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
    found: dict[Slice, None] = {}          # insertion-ordered set: linear, not quadratic
    raw_slices = cfg.get("slices") or []
    if isinstance(raw_slices, list) and len(raw_slices) > MAX_SLICES:
        raise ConfigError("slices", f"<a list of {len(raw_slices)} slices>",
                          f"lists more than {MAX_SLICES} slices; each is a chain of ~10 jobs. "
                          "For many values of rho1 use sweeps: (certified slices in a few "
                          "batch jobs, with the exact critical values)")
    for key, s in _entries(cfg, "slices", "slice", "{geometry: NAME, rho1: NUMBER}",
                           geometries):
        found.setdefault(Slice(s["geometry"], slice_rho1(s["rho1"], f"{key}.rho1")))
    slices = list(found)
    method = cfg.get("method", _default("method"))
    if method not in CONTRACT["method"].choices:
        raise ConfigError("method", method, f"must be one of {', '.join(METHODS)}")
    tol, box, res, cres = _curves_and_modes(cfg)
    st = Settings(geometries=geometries, slices=slices,
                  precision_digits=_int_setting(cfg.get("precision_digits"), "precision_digits"),
                  method=method, raw_geometries=raw, curve_tolerance=tol, modes_box=box,
                  modes_resolution=res, config_resolution=cres,
                  sweeps=_sweeps(cfg, geometries),
                  sweep_batches=_int_setting(cfg.get("sweep_batches"), "sweep_batches"),
                  completeness=_completeness(cfg, geometries),
                  trajectories=_trajectories(cfg, geometries),
                  connect=_connect(cfg, geometries),
                  panels=_panels(cfg, geometries),
                  conjecture=_conjecture(cfg), max_cusps=_max_cusps(cfg, geometries),
                  job_server=_bool_setting(cfg, "job_server"))
    return st


def _bool_setting(cfg: Mapping, key: str) -> bool:
    """The true-or-false top-level setting ``key``, checked (``--config key=true`` gives the
    text ``true``: Snakemake reads only ``True`` and ``False`` as booleans there)."""
    value = cfg.get(key, _default(key))
    if isinstance(value, str) and value.strip().lower() in ("true", "false"):
        value = value.strip().lower() == "true"
    if not isinstance(value, bool):
        raise ConfigError(key, value, "must be true or false")
    return value


def _sub_int(sub: Mapping, section: str, name: str) -> int:
    """The whole number ``sub[name]`` of the config section ``section``, checked."""
    return _int_setting(sub[name], f"{section}.{name}")


def _conjecture(cfg: Mapping) -> ConjectureStudy | None:
    if "conjecture" not in cfg:
        return None
    c = _sub_mapping(cfg, "conjecture", _section("conjecture"))
    return ConjectureStudy(
        seed=_sub_int(c, "conjecture", "seed"),
        geometries=_sub_int(c, "conjecture", "geometries"),
        slices=_sub_int(c, "conjecture", "slices"),
        batches=_sub_int(c, "conjecture", "batches"),
        digits=_sub_int(c, "conjecture", "digits"))


def _max_cusps(cfg: Mapping, geometries: Mapping) -> MaxCuspsStudy | None:
    if "max_cusps" not in cfg:
        return None
    c = _sub_mapping(cfg, "max_cusps", _section("max_cusps"))
    include = c["include"]
    if not isinstance(include, list):
        raise ConfigError("max_cusps.include", include, "must be a list of geometry names")
    for j, name in enumerate(include):
        if not isinstance(name, str) or name not in geometries:
            raise ConfigError(f"max_cusps.include[{j}]", name,
                              f"names no geometry (defined: {', '.join(geometries)})")
    start, stop = rho1_interval(c["from"], c["to"], keys=("max_cusps.from", "max_cusps.to", ""))
    n = _sub_int(c, "max_cusps", "geometries")
    if n == 0 and not include:
        raise ConfigError("max_cusps.geometries", c["geometries"],
                          "is 0 and include is empty: the study would visit no geometry")
    return MaxCuspsStudy(
        seed=_sub_int(c, "max_cusps", "seed"),
        geometries=n, include=tuple(include), start=start, stop=stop,
        batches=_sub_int(c, "max_cusps", "batches"),
        digits=_sub_int(c, "max_cusps", "digits"))


def _panels(cfg: Mapping, geometries: Mapping) -> dict[str, list[Fraction]]:
    """``panels: [{geometry: NAME, rho1: [values]}]``: one figure of small multiples each."""
    out: dict[str, list[Fraction]] = {}
    for key, pn in _entries(cfg, "panels", "panel", "{geometry: NAME, rho1: [values]}",
                            geometries):
        if pn["geometry"] in out:
            raise ConfigError(f"{key}.geometry", pn["geometry"], "has a panel already")
        vals = pn["rho1"]
        if not isinstance(vals, list) or not vals:
            raise ConfigError(f"{key}.rho1", vals, "must be a non-empty list of rho1 values")
        rs = []
        for j, v in enumerate(vals):
            rs.append(slice_rho1(v, f"{key}.rho1[{j}]"))
        out[pn["geometry"]] = rs
    return out


def _trajectories(cfg: Mapping, geometries: Mapping) -> list[Trajectory]:
    out = []
    for key, tr in _entries(cfg, "trajectories", "trajectory", "{geometry, rho1, cusp, radius}",
                            geometries):
        rho1 = slice_rho1(tr.get("rho1"), f"{key}.rho1")
        cusp = str(tr.get("cusp", ""))
        if not cusp.isalpha() or not cusp.isupper():
            raise ConfigError(f"{key}.cusp", tr.get("cusp"), "must be a cusp label (A, B, ...) "
                              "of the slice's cusps.csv")
        radius = parse_decimal(tr.get("radius", _default("trajectories[].radius")),
                               f"{key}.radius")
        if radius <= 0:
            raise ConfigError(f"{key}.radius", tr.get("radius"), "must be positive")
        contrast = tr.get("contrast", _default("trajectories[].contrast"))
        if not isinstance(contrast, bool):
            raise ConfigError(f"{key}.contrast", contrast, "must be true or false")
        out.append(Trajectory(tr["geometry"], rho1, cusp, radius, contrast))
    return out


def _connect(cfg: Mapping, geometries: Mapping) -> list[Connect]:
    out: list[Connect] = []
    for key, e in _entries(cfg, "connect", "connect", "{geometry, rho1, rho2, rho3, limits, "
                           "motion}", geometries):
        limits = stroke_limits(e.get("limits"), f"{key}.limits")
        motion = e.get("motion", _default("connect[].motion"))
        rho = joint_point(e["rho1"], e["rho2"], e["rho3"], limits, motion, key)
        c = Connect(e["geometry"], *rho, limits, motion)
        if c in out:
            raise ConfigError(key, dict(e), f"repeats connect[{out.index(c)}]")
        out.append(c)
    return out


def _sweeps(cfg: Mapping, geometries: Mapping) -> list[Sweep]:
    out: list[Sweep] = []
    for key, sw in _entries(cfg, "sweeps", "sweep", "{geometry, rho1: {from, to, step}}",
                            geometries):
        rng = sw.get("rho1")
        if not isinstance(rng, Mapping) or set(rng) != {"from", "to", "step"}:
            raise ConfigError(f"{key}.rho1", rng, "must be {from: NUMBER, to: NUMBER, step: NUMBER}")
        start, stop, step = rho1_interval(rng["from"], rng["to"], rng["step"],
                                          tuple(f"{key}.rho1.{k}" for k in ("from", "to", "step")))
        digits = _int_setting(sw.get("digits"), f"{key}.digits", "sweeps[].digits")
        s = Sweep(sw["geometry"], start, stop, step, digits)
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
        digits = _int_setting(e.get("digits"), f"{key}.digits", "completeness[].digits")
        out.append(RangeProof(e["geometry"], start, stop, digits))
    return out


def _sub_mapping(cfg: Mapping, key: str, defaults: Mapping) -> dict:
    sub = cfg.get(key) or {}
    if not isinstance(sub, Mapping):
        raise ConfigError(key, sub, f"must be a mapping with keys {', '.join(defaults)}")
    _known_keys(sub, key, tuple(defaults), f"a key of {key}")
    return {**defaults, **sub}


def _known_keys(entry: Mapping, key: str, allowed: tuple[str, ...], what: str) -> None:
    """Refuse a key of the config entry ``key`` that is not one of ``allowed`` (a typo such as
    ``rho_1``), saying which keys are."""
    for k in entry:
        if k not in allowed:
            raise ConfigError(f"{key}.{k}", entry[k], f"is not {what} (expected "
                              f"{', '.join(allowed)})")


def _curves_and_modes(cfg: Mapping):
    """``(tolerance, box, resolution, config_resolution)``; ``auto`` (the default) for the
    tolerance or the box is ``None``: the stage derives it from the slice's geometry."""
    c = _sub_mapping(cfg, "curves", _section("curves"))
    tol = None
    if str(c["tolerance"]).strip() != AUTO:
        tol = parse_decimal(c["tolerance"], "curves.tolerance")
        if tol <= 0:
            raise ConfigError("curves.tolerance", c["tolerance"], "must be a positive gap (a "
                              f"length of the joint plane), or {AUTO} to follow the slice's size")
    m = _sub_mapping(cfg, "modes", _section("modes"))
    box = None
    if not (isinstance(m["box"], str) and m["box"].strip() == AUTO):
        if not isinstance(m["box"], list) or len(m["box"]) != 4:
            raise ConfigError("modes.box", m["box"], "must be [rho2_min, rho2_max, rho3_min, "
                              f"rho3_max], or {AUTO} for the range the slice reaches")
        box = tuple(parse_decimal(x, f"modes.box[{i}]") for i, x in enumerate(m["box"]))
        if not (0 <= box[0] < box[1] and 0 <= box[2] < box[3]):
            raise ConfigError("modes.box", m["box"], "must give 0 <= min < max for rho2 and rho3")
    res = _sub_int(m, "modes", "resolution")
    cres = _sub_int(m, "modes", "config_resolution")
    return tol, box, res, cres


def check_results_geometries(st: Settings, results: str | Path = "results") -> None:
    """Refuse a config whose geometry ``NAME`` differs from the one that made
    ``results/NAME/`` (:func:`check_results_folder`, for each geometry of the config)."""
    for name, g in st.geometries.items():
        check_results_folder(g, results, f"geometries.{name}", st.raw_geometries[name])


def check_results_folder(g: Geometry, results: str | Path = "results", key: str | None = None,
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
    record = folder / "derive" / "derive.json"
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
                                 if d.is_dir() and (d.name.startswith("rho1_")
                                                    or d.name == "sweep")):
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
    for name, what in ((".snakemake", "Snakemake's records"), ("results", "the results")):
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


WORKFLOW_CONFIG = Path("config") / "config.yaml"


def check_config_files(paths: Iterable[str | Path], workflow_config: str | Path | None =
                       WORKFLOW_CONFIG, results: str | Path = "results") -> Settings:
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

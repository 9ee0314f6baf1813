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
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from .errors import ConfigError
from .exact import canonical_decimal, parse_decimal
from .geometry import Geometry

TOP_LEVEL_KEYS = ("geometries", "slices", "precision_digits", "method", "curves", "modes",
                  "sweeps", "sweep_batches", "trajectories", "panels", "conjecture",
                  "max_cusps")
CONJECTURE_DEFAULTS = {"seed": "1", "geometries": "250", "slices": "4", "batches": "8",
                       "digits": "30"}
MAX_CUSPS_DEFAULTS = {"seed": "1", "geometries": "8", "include": [], "from": "0.05",
                      "to": "50", "batches": "2", "digits": "30"}
RESERVED_GEOMETRY_NAMES = ("studies",)
MAX_SWEEP_SLICES = 1_000_000
CURVES_DEFAULTS = {"tolerance": "0.05"}
MODES_DEFAULTS = {"box": ["0", "50", "0", "50"], "resolution": "201",
                  "config_resolution": "181"}
METHODS = ("paper", "kernel")
PRECISION_RANGE = (20, 2000)
DEFAULTS = {"precision_digits": 90, "method": "paper"}


class _TextLoader(yaml.SafeLoader):
    """SafeLoader that keeps numbers as their text."""


def _as_text(loader: yaml.SafeLoader, node: yaml.Node) -> str:
    return loader.construct_scalar(node)


_TextLoader.add_constructor("tag:yaml.org,2002:float", _as_text)
_TextLoader.add_constructor("tag:yaml.org,2002:int", _as_text)


def load_text_yaml(path: str | Path) -> dict:
    """Load a YAML (or JSON) config file, numbers kept as text."""
    with open(path, encoding="utf-8") as f:
        data = yaml.load(f, Loader=_TextLoader)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(str(path), type(data).__name__, "must be a mapping of config keys")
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


def load_config(paths: Iterable[str | Path], overrides: Mapping | None = None) -> dict:
    """Merge config files in order (later ones win), then ``overrides``."""
    cfg: dict = {}
    for p in paths:
        cfg = merge(cfg, load_text_yaml(p))
    if overrides:
        cfg = merge(cfg, {k: _textify(v) for k, v in overrides.items()})
    return cfg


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


@dataclass(frozen=True)
class Slice:
    """A slice of the joint space: a geometry and a value of ``rho1``."""

    geometry: str
    rho1: Fraction

    @property
    def rho1_text(self) -> str:
        return canonical_decimal(self.rho1)


@dataclass(frozen=True)
class Sweep:
    """A sweep of ``rho1`` over ``from, from + step, ..., <= to`` for one geometry."""

    geometry: str
    start: Fraction
    stop: Fraction
    step: Fraction
    digits: int = 30

    @property
    def count(self) -> int:
        return int((self.stop - self.start) // self.step) + 1


@dataclass(frozen=True)
class Trajectory:
    """A loop of the joint slice around a cusp (named as in the slice's ``cusps.csv``)."""

    geometry: str
    rho1: Fraction
    cusp: str
    radius: Fraction
    contrast: bool = True

    @property
    def rho1_text(self) -> str:
        return canonical_decimal(self.rho1)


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


@dataclass
class Settings:
    geometries: dict[str, Geometry]
    slices: list[Slice]
    precision_digits: int = 90
    method: str = "paper"
    raw_geometries: dict[str, dict[str, str]] = field(default_factory=dict)
    curve_tolerance: Fraction = Fraction(1, 20)
    modes_box: tuple[Fraction, Fraction, Fraction, Fraction] = (Fraction(0), Fraction(50),
                                                               Fraction(0), Fraction(50))
    modes_resolution: int = 201
    config_resolution: int = 181
    sweeps: list[Sweep] = field(default_factory=list)
    sweep_batches: int = 4
    trajectories: list[Trajectory] = field(default_factory=list)
    panels: dict[str, list[Fraction]] = field(default_factory=dict)
    conjecture: ConjectureStudy | None = None
    max_cusps: MaxCuspsStudy | None = None

    def modes_json(self) -> str:
        """The raster settings as JSON text, for a rule's params."""
        return json.dumps({"box": [str(x) for x in self.modes_box],
                           "resolution": self.modes_resolution,
                           "config_resolution": self.config_resolution})

    def geometry_json(self, name: str) -> str:
        """A geometry as JSON of its exact decimal text, for a rule's params."""
        return json.dumps({"name": name, **self.raw_geometries[name]}, sort_keys=True)


def _entries(cfg: Mapping, name: str, kind: str, what: str, allowed: tuple[str, ...],
             required: tuple[str, ...], geometries: Mapping):
    """The entries of the list ``cfg[name]`` (slices, sweeps, ...), each checked for its shape,
    its keys and the geometry it names; yields ``(key, entry)``."""
    items = cfg.get(name) or []
    if not isinstance(items, list):
        raise ConfigError(name, items, f"must be a list of {what}")
    for i, e in enumerate(items):
        key = f"{name}[{i}]"
        if not isinstance(e, Mapping):
            raise ConfigError(key, e, f"must be a mapping {what}")
        for k in e:
            if k not in allowed:
                raise ConfigError(f"{key}.{k}", e[k], f"is not a {kind} key (expected "
                                  f"{', '.join(allowed)})")
        missing = [k for k in required if k not in e]
        if missing:
            both = "both " if len(required) == 2 else ""
            raise ConfigError(key, dict(e), f"needs {both}{' and '.join(required)}")
        if e["geometry"] not in geometries:
            raise ConfigError(f"{key}.geometry", e["geometry"],
                              f"names no geometry (defined: {', '.join(geometries)})")
        yield key, e


def _int_setting(cfg: Mapping, key: str, lo: int, hi: int) -> int:
    v = cfg.get(key, DEFAULTS.get(key))
    text = str(v).strip()
    if isinstance(v, bool) or not text.lstrip("+").isdigit():
        raise ConfigError(key, v, f"must be a whole number of decimal digits in [{lo}, {hi}]")
    n = int(text)
    if not lo <= n <= hi:
        raise ConfigError(key, v, f"is out of range: give a value in [{lo}, {hi}]")
    return n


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
        if name in RESERVED_GEOMETRY_NAMES:
            raise ConfigError(f"geometries.{name}", name, "is reserved (results/studies/ holds "
                              "the studies): choose another name")
        if not isinstance(name, str) or not name.replace("_", "").replace("-", "").isalnum():
            raise ConfigError(f"geometries.{name}", name, "must be a name of letters, digits, "
                              "'-' and '_' (it is used in paths)")
        if not isinstance(values, Mapping):
            raise ConfigError(f"geometries.{name}", values, "must map A2x, A3x, A3y, d1, d2, d3 "
                              "to numbers")
        geometries[name] = Geometry.from_text(name, values)
        raw[name] = {k: str(values[k]).strip() for k in values}
    slices: list[Slice] = []
    for key, s in _entries(cfg, "slices", "slice", "{geometry: NAME, rho1: NUMBER}",
                           ("geometry", "rho1"), ("geometry", "rho1"), geometries):
        rho1 = parse_decimal(s["rho1"], f"{key}.rho1")
        if rho1 <= 0:
            raise ConfigError(f"{key}.rho1", s["rho1"], "must be a positive leg length")
        sl = Slice(s["geometry"], rho1)
        if sl not in slices:
            slices.append(sl)
    method = cfg.get("method", DEFAULTS["method"])
    if method not in METHODS:
        raise ConfigError("method", method, f"must be one of {', '.join(METHODS)}")
    tol, box, res, cres = _curves_and_modes(cfg)
    st = Settings(geometries=geometries, slices=slices,
                  precision_digits=_int_setting(cfg, "precision_digits", *PRECISION_RANGE),
                  method=method, raw_geometries=raw, curve_tolerance=tol, modes_box=box,
                  modes_resolution=res, config_resolution=cres,
                  sweeps=_sweeps(cfg, geometries),
                  sweep_batches=_int_setting({"sweep_batches": cfg.get("sweep_batches", "4")},
                                             "sweep_batches", 1, 64),
                  trajectories=_trajectories(cfg, geometries),
                  panels=_panels(cfg, geometries),
                  conjecture=_conjecture(cfg), max_cusps=_max_cusps(cfg, geometries))
    return st


def _sub_int(sub: Mapping, section: str, name: str, lo: int, hi: int) -> int:
    """The whole number ``sub[name]`` of the config section ``section``, checked."""
    return _int_setting({f"{section}.{name}": sub[name]}, f"{section}.{name}", lo, hi)


def _conjecture(cfg: Mapping) -> ConjectureStudy | None:
    if "conjecture" not in cfg:
        return None
    c = _sub_mapping(cfg, "conjecture", CONJECTURE_DEFAULTS)
    return ConjectureStudy(
        seed=_sub_int(c, "conjecture", "seed", 0, 2**31),
        geometries=_sub_int(c, "conjecture", "geometries", 1, 100_000),
        slices=_sub_int(c, "conjecture", "slices", 1, 1000),
        batches=_sub_int(c, "conjecture", "batches", 1, 256),
        digits=_sub_int(c, "conjecture", "digits", 20, PRECISION_RANGE[1]))


def _max_cusps(cfg: Mapping, geometries: Mapping) -> MaxCuspsStudy | None:
    if "max_cusps" not in cfg:
        return None
    c = _sub_mapping(cfg, "max_cusps", MAX_CUSPS_DEFAULTS)
    include = c["include"]
    if not isinstance(include, list):
        raise ConfigError("max_cusps.include", include, "must be a list of geometry names")
    for j, name in enumerate(include):
        if name not in geometries:
            raise ConfigError(f"max_cusps.include[{j}]", name,
                              f"names no geometry (defined: {', '.join(geometries)})")
    start = parse_decimal(c["from"], "max_cusps.from")
    stop = parse_decimal(c["to"], "max_cusps.to")
    if start <= 0:
        raise ConfigError("max_cusps.from", c["from"], "must be a positive leg length")
    if start >= stop:
        raise ConfigError("max_cusps.from", c["from"], f"must be below to ({c['to']})")
    n = _sub_int(c, "max_cusps", "geometries", 0, 10_000)
    if n == 0 and not include:
        raise ConfigError("max_cusps.geometries", c["geometries"],
                          "is 0 and include is empty: the study would visit no geometry")
    return MaxCuspsStudy(
        seed=_sub_int(c, "max_cusps", "seed", 0, 2**31),
        geometries=n, include=tuple(include), start=start, stop=stop,
        batches=_sub_int(c, "max_cusps", "batches", 1, 256),
        digits=_sub_int(c, "max_cusps", "digits", 20, PRECISION_RANGE[1]))


def _panels(cfg: Mapping, geometries: Mapping) -> dict[str, list[Fraction]]:
    """``panels: [{geometry: NAME, rho1: [values]}]``: one figure of small multiples each."""
    out: dict[str, list[Fraction]] = {}
    for key, pn in _entries(cfg, "panels", "panel", "{geometry: NAME, rho1: [values]}",
                            ("geometry", "rho1"), ("geometry", "rho1"), geometries):
        if pn["geometry"] in out:
            raise ConfigError(f"{key}.geometry", pn["geometry"], "has a panel already")
        vals = pn["rho1"]
        if not isinstance(vals, list) or not vals:
            raise ConfigError(f"{key}.rho1", vals, "must be a non-empty list of rho1 values")
        rs = []
        for j, v in enumerate(vals):
            r = parse_decimal(v, f"{key}.rho1[{j}]")
            if r <= 0:
                raise ConfigError(f"{key}.rho1[{j}]", v, "must be a positive leg length")
            rs.append(r)
        out[pn["geometry"]] = rs
    return out


def _trajectories(cfg: Mapping, geometries: Mapping) -> list[Trajectory]:
    out = []
    for key, tr in _entries(cfg, "trajectories", "trajectory", "{geometry, rho1, cusp, radius}",
                            ("geometry", "rho1", "cusp", "radius", "contrast"),
                            ("geometry", "rho1", "cusp"), geometries):
        rho1 = parse_decimal(tr.get("rho1"), f"{key}.rho1")
        if rho1 <= 0:
            raise ConfigError(f"{key}.rho1", tr.get("rho1"), "must be a positive leg length")
        cusp = str(tr.get("cusp", ""))
        if not cusp.isalpha() or not cusp.isupper():
            raise ConfigError(f"{key}.cusp", tr.get("cusp"), "must be a cusp label (A, B, ...) "
                              "of the slice's cusps.csv")
        radius = parse_decimal(tr.get("radius", "0.5"), f"{key}.radius")
        if radius <= 0:
            raise ConfigError(f"{key}.radius", tr.get("radius"), "must be positive")
        contrast = tr.get("contrast", True)
        if not isinstance(contrast, bool):
            raise ConfigError(f"{key}.contrast", contrast, "must be true or false")
        out.append(Trajectory(tr["geometry"], rho1, cusp, radius, contrast))
    return out


def _sweeps(cfg: Mapping, geometries: Mapping) -> list[Sweep]:
    out: list[Sweep] = []
    for key, sw in _entries(cfg, "sweeps", "sweep", "{geometry, rho1: {from, to, step}}",
                            ("geometry", "rho1", "digits"), ("geometry", "rho1"), geometries):
        rng = sw.get("rho1")
        if not isinstance(rng, Mapping) or set(rng) != {"from", "to", "step"}:
            raise ConfigError(f"{key}.rho1", rng, "must be {from: NUMBER, to: NUMBER, step: NUMBER}")
        start = parse_decimal(rng["from"], f"{key}.rho1.from")
        stop = parse_decimal(rng["to"], f"{key}.rho1.to")
        step = parse_decimal(rng["step"], f"{key}.rho1.step")
        if step <= 0:
            raise ConfigError(f"{key}.rho1.step", rng["step"], "must be positive")
        if start <= 0:
            raise ConfigError(f"{key}.rho1.from", rng["from"], "must be a positive leg length")
        if start > stop:
            raise ConfigError(f"{key}.rho1.from", rng["from"], f"must not exceed to ({rng['to']})")
        digits = _int_setting({f"{key}.digits": sw.get("digits", "30")}, f"{key}.digits", 20,
                              PRECISION_RANGE[1])
        s = Sweep(sw["geometry"], start, stop, step, digits)
        if s.count > MAX_SWEEP_SLICES:
            raise ConfigError(f"{key}.rho1.step", rng["step"],
                              f"gives {s.count} slices; at most {MAX_SWEEP_SLICES}")
        if any(o.geometry == s.geometry for o in out):
            raise ConfigError(f"{key}.geometry", s.geometry, "has a sweep already (one sweep "
                              "per geometry: widen its range instead)")
        out.append(s)
    return out


def _sub_mapping(cfg: Mapping, key: str, defaults: Mapping) -> dict:
    sub = cfg.get(key) or {}
    if not isinstance(sub, Mapping):
        raise ConfigError(key, sub, f"must be a mapping with keys {', '.join(defaults)}")
    for k in sub:
        if k not in defaults:
            raise ConfigError(f"{key}.{k}", sub[k], f"is not a key of {key} (expected "
                              f"{', '.join(defaults)})")
    return {**defaults, **sub}


def _curves_and_modes(cfg: Mapping):
    c = _sub_mapping(cfg, "curves", CURVES_DEFAULTS)
    tol = parse_decimal(c["tolerance"], "curves.tolerance")
    if not 0 < tol <= 5:
        raise ConfigError("curves.tolerance", c["tolerance"], "must be a gap in (0, 5] length units")
    m = _sub_mapping(cfg, "modes", MODES_DEFAULTS)
    if not isinstance(m["box"], list) or len(m["box"]) != 4:
        raise ConfigError("modes.box", m["box"], "must be [rho2_min, rho2_max, rho3_min, rho3_max]")
    box = tuple(parse_decimal(x, f"modes.box[{i}]") for i, x in enumerate(m["box"]))
    if not (0 <= box[0] < box[1] and 0 <= box[2] < box[3]):
        raise ConfigError("modes.box", m["box"], "must give 0 <= min < max for rho2 and rho3")
    res = _sub_int(m, "modes", "resolution", 11, 2001)
    cres = _sub_int(m, "modes", "config_resolution", 11, 2001)
    return tol, box, res, cres


def geometry_from_json(text: str) -> Geometry:
    """The geometry a rule passes as JSON text (see :meth:`Settings.geometry_json`)."""
    d = json.loads(text)
    name = d.pop("name")
    return Geometry.from_text(name, d)

"""Config files read as text: YAML (or JSON) whose numbers stay the text the user wrote, merged
in Snakemake's order, with the file and line of every problem.

YAML numbers are kept as the text the user wrote (a loader whose int and float constructors
return the scalar's text), so ``14.98`` becomes ``Fraction(749, 50)`` exactly downstream and
``17``, ``17.0`` and ``"17.00"`` name one slice.

>>> merge({"a": {"b": 1, "c": 2}, "l": [1]}, {"a": {"b": 3}, "l": [2]})
{'a': {'b': 3, 'c': 2}, 'l': [2]}
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from ..core.errors import ConfigFileError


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

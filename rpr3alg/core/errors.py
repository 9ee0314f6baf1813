"""The errors the pipeline raises on purpose, each saying what to change."""
from __future__ import annotations


class Rpr3algError(Exception):
    """Base class: an error whose message is meant for the user, printed without traceback."""


class ConfigError(Rpr3algError):
    """A config entry breaks a rule; the message names the key, the value and the rule."""

    def __init__(self, key: str, value: object, rule: str):
        self.key, self.value, self.rule = key, value, rule
        super().__init__(f"config key '{key}' = {value!r} {rule}")


class ConfigFileError(ConfigError):
    """A config file cannot be read as a config: missing, empty, not YAML, a key twice."""

    def __init__(self, path: object, rule: str, line: int | None = None,
                 column: int | None = None):
        self.path, self.line, self.column = str(path), line, column
        where = f"config file '{path}'"
        if line is not None:
            where += f", line {line}" + (f", column {column}" if column is not None else "")
        Rpr3algError.__init__(self, f"{where}: {rule}")
        self.key, self.value, self.rule = str(path), None, rule


class GeometryError(ConfigError):
    """The geometry cannot be a 3-RPR manipulator (triangle cannot close, collinear base ...)."""


class DegenerateError(Rpr3algError):
    """A stage met a case it cannot decide (no degree-24 factor Q, a vanishing resultant ...)."""


class CertificationError(Rpr3algError):
    """Ball arithmetic could not decide a question even at the highest precision tried."""


class ArtifactError(Rpr3algError):
    """An artifact is missing, damaged, truncated or does not match the sidecar that made it;
    the message names the file and what to do (delete it and rerun the stage that made it)."""


class LimitError(Rpr3algError):
    """A job reached a limit it declares (a step cap, its memory or its runtime) before its
    result was complete; the message names the limit and the setting to change."""


class WriteError(Rpr3algError):
    """A file or folder the pipeline must write cannot be written (no space left on the
    device, a file-size limit, a read-only folder); the message names it, the cause and what to
    change. Nothing partly written is left behind."""

"""The stage registry: every stage of the workflow declared once.

A stage is one rule of ``rules/``, one command ``python -m rpr3alg <stage>`` and one ``run()`` of
a module. Its entry here names the module, the paths of its outputs (patterns with the rule's
wildcards), the outputs of other stages it reads, and its parameters with their types. From it:

- the command line is generated (:func:`rpr3alg.workflow.cli.build_parser`): one option per
  input, output and parameter, named as the ``run()`` keyword;
- a rule takes its paths and its shell command from it (``stage_inputs``, ``stage_outputs``,
  ``stage_shell`` in ``rules/common.smk``): every output the rule declares is passed to the
  stage, and a stage writes exactly those.

Adding a stage: one entry here, one module with its ``run()``, one rule file.

>>> STAGES["roots"].module
'steps.roots'
>>> output_path("roots", "table")
'results/{geometry}/rho1_{rho1}/roots.csv'
"""
from __future__ import annotations

import importlib
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction

from ..core.checks import leg_length, route_setting
from ..core.exact import parse_decimal
from ..core.geometry import Geometry

GEOMETRY = "results/{geometry}"
DERIVE = f"{GEOMETRY}/derive"
SLICE = f"{GEOMETRY}/rho1_{{rho1}}"
SWEEP = f"{GEOMETRY}/sweep"
STUDIES = "results/studies"


# --- parameter types: text of the command line -> the value run() receives -------------------

def geometry(text: str) -> Geometry:
    """A geometry as JSON of its exact decimal text (``Settings.geometry_json``)."""
    d = json.loads(text)
    name = d.pop("name")
    return Geometry.from_text(name, d)


def geometries(text: str) -> list[Geometry]:
    """A JSON list of geometries (as :func:`geometry`)."""
    return [geometry(json.dumps(d)) for d in json.loads(text)]


def rho1(text: str) -> Fraction:
    return leg_length(text, "rho1")


def decimal(text: str) -> Fraction:
    """An exact number: decimal text, or ``p/q`` as the rules write the config's rationals."""
    if "/" in text:
        num, _, den = text.partition("/")
        return Fraction(int(num), int(den))
    return parse_decimal(text, "value")


def decimal_or_auto(text: str) -> Fraction | None:
    """``auto`` (the stage's default, from the slice) or an exact number."""
    return None if text == "auto" else decimal(text)


def decimal_range(text: str) -> tuple[Fraction, ...]:
    """``from:to`` or ``from:to:step``, exact numbers."""
    return tuple(decimal(x) for x in text.split(":"))


def raster(text: str) -> dict:
    """The raster settings as JSON: ``box`` (``auto`` or four decimals), the resolutions."""
    d = json.loads(text)
    return {"box": None if d["box"] == "auto" else tuple(Fraction(x) for x in d["box"]),
            "resolution": int(d["resolution"]), "config_resolution": int(d["config_resolution"])}


def json_value(text: str):
    """A value given as JSON text (lists of entries, their numbers as exact text)."""
    return json.loads(text)


def boolean(text: str) -> bool:
    if text not in ("true", "false"):
        raise ValueError(f"{text!r} is not true or false")
    return text == "true"


@dataclass(frozen=True)
class Param:
    convert: Callable[[str], object] = str
    many: bool = False
    help: str = ""


@dataclass(frozen=True)
class Stage:
    """One stage: its module (with ``run()``), help, inputs (``name -> (stage, output)`` or
    ``(stage, output, "many")`` for a list of files of that output), outputs
    (``name -> path pattern``) and parameters (``name -> Param``)."""

    module: str
    help: str
    inputs: dict[str, tuple] = field(default_factory=dict)
    outputs: dict[str, str] = field(default_factory=dict)
    params: dict[str, Param] = field(default_factory=dict)

    def function(self, name: str) -> str:
        """The function of the module that runs stage ``name``: ``run`` for the stage named as
        its module, ``run_<name>`` for the other stages of a module (``sweeps.sweep`` runs
        ``sweep_Q``, ``sweep_batch`` and ``sweep``)."""
        return "run" if self.module.rsplit(".", 1)[-1] == name else f"run_{name}"


GEO = Param(geometry, help="the geometry as JSON of its decimal text")
RHO1 = Param(rho1, help="the slice's rho1 (decimal text)")
DIGITS = Param(int, help="decimal digits of the certified balls")
ROUTE = Param(route_setting, help="paper (McAree's condition) or kernel (the kernel's tangency)")


def _derive(*names: str) -> dict[str, tuple]:
    return {n: ("derive", n) for n in names}


STAGES: dict[str, Stage] = {
    # the paper's algorithm, Section 4.2, steps 1-7
    "derive": Stage(
        "steps.derive", "derive F1, E1, J, K and the direct kinematics (equations (1)-(17))",
        outputs={**{n: f"{DERIVE}/{n}.poly" for n in ("F1", "E1", "J", "K", "K2", "DK")},
                 "equations": f"{DERIVE}/equations.txt", "sidecar": f"{DERIVE}/derive.json"},
        params={"geometry": GEO}),
    "resultant": Stage(
        "steps.resultant", "Res_a of the route's pair at rho1 (step 4)",
        inputs=_derive("F1", "E1", "J", "K"),
        outputs={"poly": f"{SLICE}/resultant.poly", "sidecar": f"{SLICE}/resultant.json"},
        params={"rho1": RHO1, "method": ROUTE}),
    "factor": Stage(
        "steps.factor", "the factorisation (18) and Q",
        inputs={"resultant": ("resultant", "poly")},
        outputs={"table": f"{SLICE}/factors.csv", "Q": f"{SLICE}/Q.poly",
                 "sidecar": f"{SLICE}/factors.json"},
        params={"method": ROUTE}),
    "roots": Stage(
        "steps.roots", "certified real roots of Q at the exact h (step 5)",
        inputs={"Q": ("factor", "Q")},
        outputs={"table": f"{SLICE}/roots.csv", "sidecar": f"{SLICE}/roots.json"},
        params={"geometry": GEO, "digits": DIGITS, "method": ROUTE}),
    "backsub": Stage(
        "steps.backsub", "alpha for each root of Q and the cusp condition (steps 5'-6')",
        inputs={**_derive("F1", "E1", "J", "K"), "Q": ("factor", "Q"),
                "roots": ("roots", "table")},
        outputs={"table": f"{SLICE}/couples.csv", "sidecar": f"{SLICE}/couples.json"},
        params={"geometry": GEO, "rho1": RHO1, "digits": DIGITS, "method": ROUTE}),
    "cusps": Stage(
        "steps.cusps", "the triple-solution check (step 7)",
        inputs={"couples": ("backsub", "table"), "roots": ("roots", "table"),
                **_derive("DK", "F1", "E1", "J", "K", "K2"), "Q": ("factor", "Q")},
        outputs={"cusps": f"{SLICE}/cusps.csv", "rejected": f"{SLICE}/rejected.csv",
                 "completeness": f"{SLICE}/completeness.csv", "sidecar": f"{SLICE}/cusps.json"},
        params={"geometry": GEO, "rho1": RHO1, "digits": DIGITS, "method": ROUTE}),
    # the slice as a designer reads it (Figs. 3 and 4)
    "curves": Stage(
        "maps.curves", "trace the whole singular curve of a slice",
        inputs=_derive("F1"),
        outputs={"table": f"{SLICE}/curves.csv", "sidecar": f"{SLICE}/curves.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "tolerance": Param(decimal_or_auto, help="largest gap in the joint plane, or "
                                   "auto")}),
    "modes": Stage(
        "maps.modes", "assembly modes over the slice, per region and raster",
        inputs={"DK": ("derive", "DK"), "curves": ("curves", "table")},
        outputs={"modes": f"{SLICE}/modes.csv", "regions": f"{SLICE}/regions.csv",
                 "config_regions": f"{SLICE}/config_regions.csv",
                 "config_modes": f"{SLICE}/config_modes.csv", "sidecar": f"{SLICE}/modes.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "raster": Param(raster, help="JSON: box (or auto), resolution, "
                                "config_resolution")}),
    "figures": Stage(
        "maps.figures", "the joint and configuration-space figures of a slice",
        inputs={"modes": ("modes", "modes"), "config_regions": ("modes", "config_regions"),
                "config_modes": ("modes", "config_modes"), "curves": ("curves", "table"),
                "cusps": ("cusps", "cusps"), "DK": ("derive", "DK")},
        outputs={"joint_png": f"{SLICE}/joint.png", "joint_svg": f"{SLICE}/joint.svg",
                 "config_png": f"{SLICE}/config.png", "config_svg": f"{SLICE}/config.svg",
                 "sidecar": f"{SLICE}/figures.json"},
        params={"geometry": GEO, "rho1": RHO1}),
    "table": Stage(
        "maps.table", "the certified cusps as a LaTeX table (the layout of the paper's Table 1)",
        inputs={"cusps": ("cusps", "cusps")},
        outputs={"tex": f"{SLICE}/cusps.tex", "sidecar": f"{SLICE}/table.json"},
        params={"rho1": RHO1}),
    "trajectory": Stage(
        "maps.trajectory", "a loop around a cusp: a change of assembly mode without singularity",
        inputs={"curves": ("curves", "table"), "cusps": ("cusps", "cusps"),
                "DK": ("derive", "DK")},
        outputs={"table": f"{SLICE}/trajectory_{{cusp}}.csv",
                 "contrast_table": f"{SLICE}/trajectory_{{cusp}}_contrast.csv",
                 "summary": f"{SLICE}/trajectory_{{cusp}}_summary.json",
                 "gif": f"{SLICE}/trajectory_{{cusp}}.gif",
                 **{f"{k}_{ext}": f"{SLICE}/trajectory_{{cusp}}_{k}.{ext}"
                    for k in ("joint", "config", "manipulator") for ext in ("png", "svg")},
                 "sidecar": f"{SLICE}/trajectory_{{cusp}}.json"},
        params={"geometry": GEO, "rho1": RHO1, "cusp": Param(str, help="the cusp's label"),
                "radius": Param(decimal, help="radius of the loop (joint plane)"),
                "contrast": Param(boolean, help="true: also a loop around no cusp")}),
    "aspects": Stage(
        "maps.aspects", "the aspects of a slice: its singularity-free regions of (alpha, theta1), "
        "without and within leg strokes",
        inputs={"curves": ("curves", "table"), "regions": ("modes", "regions")},
        outputs={"table": f"{SLICE}/aspects.csv", "region_aspects": f"{SLICE}/aspects_regions.csv",
                 "png": f"{SLICE}/aspects.png", "svg": f"{SLICE}/aspects.svg",
                 "sidecar": f"{SLICE}/aspects.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "limits": Param(json_value, help="JSON list of the strokes [lo, hi] to cut by")}),
    "connect": Stage(
        "maps.connect", "which assembly modes of a joint point are joined without singularity, "
        "within leg strokes, and by what motion",
        inputs={"curves": ("curves", "table")},
        outputs={"modes": f"{SLICE}/connect_modes.csv", "pairs": f"{SLICE}/connectivity.csv",
                 "joint_aspects": f"{SLICE}/aspects_joint.csv", "motions": f"{SLICE}/connect",
                 "png": f"{SLICE}/connect.png", "svg": f"{SLICE}/connect.svg",
                 "gif": f"{SLICE}/connect.gif", "sidecar": f"{SLICE}/connect.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "points": Param(json_value, help="JSON list of the slice's connect entries "
                                "{rho2, rho3, limits, motion}")}),
    "panel": Stage(
        "maps.figures", "small multiples of slices (the paper's Fig. 5)",
        inputs={"modes": ("modes", "modes", "many"), "curves": ("curves", "table", "many"),
                "cusps": ("cusps", "cusps", "many")},
        outputs={"png": f"{GEOMETRY}/panel.png", "svg": f"{GEOMETRY}/panel.svg",
                 "sidecar": f"{GEOMETRY}/panel.json"},
        params={"rho1": Param(rho1, many=True, help="the slices' rho1"),
                "title": Param(str, help="the figure's title")}),
    # rho1 symbolic: sweeps and critical values
    "sweep_Q": Stage(
        "sweeps.sweep", "Q(t, h, rho1) with rho1 symbolic, once per geometry",
        inputs=_derive("J", "K"),
        outputs={"Q": f"{SWEEP}/Q_symbolic.poly", "cofactors": f"{SWEEP}/cofactors_symbolic.poly",
                 "sidecar": f"{SWEEP}/Q_symbolic.json"},
        params={"geometry": GEO}),
    "sweep_batch": Stage(
        "sweeps.sweep", "one batch of certified slices of a sweep",
        inputs={"Q": ("sweep_Q", "Q")},
        outputs={"table": f"{SWEEP}/batch_{{batch}}.csv", "cusps": f"{SWEEP}/cusps_{{batch}}.csv",
                 "sidecar": f"{SWEEP}/batch_{{batch}}.json"},
        params={"geometry": GEO, "rho1_range": Param(decimal_range, help="from:to:step"),
                "batch": Param(int), "batches": Param(int), "digits": DIGITS}),
    "critical": Stage(
        "sweeps.critical", "exact critical values of rho1, where the cusp count changes",
        inputs={"Q": ("sweep_Q", "Q"), "cofactors": ("sweep_Q", "cofactors"),
                "completeness": ("completeness", "table")},
        outputs={"table": f"{GEOMETRY}/critical_rho1.csv",
                 "sidecar": f"{GEOMETRY}/critical_rho1.json"},
        params={"geometry": GEO, "rho1_range": Param(decimal_range, help="from:to"),
                "digits": DIGITS}),
    "completeness": Stage(
        "sweeps.completeness", "no cusp outside Q for every rho1 of a range, by proof",
        inputs={"Q": ("sweep_Q", "Q"), "cofactors": ("sweep_Q", "cofactors"),
                **_derive("J", "K", "K2", "DK")},
        outputs={"table": f"{GEOMETRY}/completeness_rho1.csv",
                 "sidecar": f"{GEOMETRY}/completeness.json"},
        params={"geometry": GEO, "rho1_range": Param(decimal_range, help="from:to"),
                "digits": DIGITS}),
    "sweep": Stage(
        "sweeps.sweep", "merge the batches of a sweep, draw the counts",
        inputs={"batches": ("sweep_batch", "table", "many"),
                "batch_cusps": ("sweep_batch", "cusps", "many"),
                "critical": ("critical", "table"), "completeness": ("completeness", "table")},
        outputs={"sweep": f"{GEOMETRY}/sweep.csv", "cusps": f"{GEOMETRY}/sweep_cusps.csv",
                 "png": f"{GEOMETRY}/sweep_counts.png", "svg": f"{GEOMETRY}/sweep_counts.svg",
                 "sidecar": f"{GEOMETRY}/sweep.json"}),
    "explorer": Stage(
        "maps.explorer", "one self-contained HTML page to explore a sweep: slices, cusps, "
        "modes, critical values",
        inputs={"sweep": ("sweep", "sweep"), "cusps": ("sweep", "cusps"),
                "critical": ("critical", "table"), **_derive("F1", "DK")},
        outputs={"html": f"{GEOMETRY}/explorer.html", "sidecar": f"{GEOMETRY}/explorer.json"},
        params={"geometry": GEO}),
    "surface": Stage(
        "maps.surface", "the joint-space singularity surface as a mesh (Fig. 6)",
        inputs={"F1": ("derive", "F1"), "cusps": ("sweep", "cusps")},
        outputs={"ply": f"{GEOMETRY}/surface.ply", "cusp_curve": f"{GEOMETRY}/cusp_curve.csv",
                 "png": f"{GEOMETRY}/surface.png", "sidecar": f"{GEOMETRY}/surface.json"},
        params={"geometry": GEO, "rho1_range": Param(decimal_range, help="from:to:step")}),
    # studies over many geometries
    "conjecture_batch": Stage(
        "studies.conjecture", "the paper's conjecture on every factor of the resultant, a batch",
        outputs={"table": f"{STUDIES}/conjecture/batch_{{batch}}.csv",
                 "sidecar": f"{STUDIES}/conjecture/batch_{{batch}}.json"},
        params={"seed": Param(int), "geometries": Param(int), "slices": Param(int),
                "batch": Param(int), "batches": Param(int), "digits": DIGITS}),
    "conjecture": Stage(
        "studies.conjecture", "merge a conjecture study, print its verdict",
        inputs={"batches": ("conjecture_batch", "table", "many")},
        outputs={"table": f"{STUDIES}/conjecture/factors.csv",
                 "exceptions": f"{STUDIES}/conjecture/exceptions.csv",
                 "verdict": f"{STUDIES}/conjecture/verdict.txt",
                 "sidecar": f"{STUDIES}/conjecture/factors.json"},
        params={"seed": Param(int)}),
    "max_cusps_batch": Stage(
        "studies.max_cusps", "the maximum cusp count of geometries, a batch",
        outputs={"table": f"{STUDIES}/max_cusps/batch_{{batch}}.csv",
                 "sidecar": f"{STUDIES}/max_cusps/batch_{{batch}}.json"},
        params={"seed": Param(int), "geometries": Param(int),
                "include": Param(geometries, help="named geometries as a JSON list"),
                "rho1_range": Param(decimal_range, help="from:to"), "batch": Param(int),
                "batches": Param(int), "digits": DIGITS}),
    "max_cusps": Stage(
        "studies.max_cusps", "merge a maximum-cusp study, prove and draw its maxima",
        inputs={"batches": ("max_cusps_batch", "table", "many")},
        outputs={"table": f"{STUDIES}/max_cusps/max_cusps.csv",
                 "cusps": f"{STUDIES}/max_cusps/proving_cusps.csv",
                 "verdict": f"{STUDIES}/max_cusps/verdict.txt",
                 "sidecar": f"{STUDIES}/max_cusps/max_cusps.json",
                 "figures": f"{STUDIES}/max_cusps/figures"},
        params={"include": Param(geometries, help="named geometries as a JSON list"),
                "digits": DIGITS}),
}


def output_path(stage: str, name: str) -> str:
    """The path pattern of output ``name`` of ``stage``."""
    return STAGES[stage].outputs[name]


def input_path(stage: str, name: str) -> str:
    """The path pattern of input ``name`` of ``stage`` (an output of the stage that makes it)."""
    src, out = STAGES[stage].inputs[name][:2]
    return output_path(src, out)


def is_many(stage: str, name: str) -> bool:
    """True when input ``name`` of ``stage`` is a list of files."""
    return len(STAGES[stage].inputs[name]) == 3


def stage_runner(stage: str) -> Callable:
    """The function that runs ``stage`` (:meth:`Stage.function` of its module, imported)."""
    st = STAGES[stage]
    return getattr(importlib.import_module(f"rpr3alg.{st.module}"), st.function(stage))


def check_stage_inputs(stage: str, inputs: dict[str, str | list[str]],
                       parameters: dict | None = None) -> None:
    """Refuse to run ``stage`` on an input file (``inputs``: its run() keywords, a list of
    files for the inputs that take several) that its sidecar does not vouch for, by checksum
    and, with ``parameters`` (:func:`rpr3alg.core.artifacts.job_parameters` of the job), by the
    geometry, rho1 and route it records (:func:`rpr3alg.core.artifacts.check_input`): the one
    guard of the stage commands and of the notebook API."""
    from ..core.artifacts import check_input    # python-flint: not for the Snakefile's import
    for arg in STAGES[stage].inputs:
        v = inputs[arg]
        for path in v if isinstance(v, list) else [v]:
            check_input(path, parameters)

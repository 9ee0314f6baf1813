"""The stage registry: every stage of the workflow declared once.

A stage is one rule, one command ``python -m rpr3alg <stage>`` and one ``run()`` of a module.
Its entry here names the module, the paths of its outputs (patterns with the rule's
wildcards), the outputs of other stages it reads, its parameters with their types and their
sources, and its rule (message, memory, runtime, report). From it:

- the command line is generated (:func:`rpr3alg.workflow.cli.build_parser`): one option per
  input, output and parameter, named as the ``run()`` keyword;
- the rule is generated (``rules/stages.smk``, with ``rules/common.smk``): its paths, its log
  and benchmark (:func:`log_path`), its parameters from their sources and its shell command;
  every output the rule declares is passed to the stage, and a stage writes exactly those;
- the notebook API runs the stage's ``run()`` on the same paths (:mod:`rpr3alg.notebook`).

Adding a stage: one entry here and one module with its ``run()``; a function in its wing of
``rules/`` only when a parameter comes from somewhere new.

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

# The results layout, written once: a folder per geometry (its derive record, a folder per
# slice, its sweep), the studies beside them.
RESULTS = "results"
GEOMETRY = f"{RESULTS}/{{geometry}}"
DERIVE = f"{GEOMETRY}/derive"
SLICE_FOLDER_PREFIX = "rho1_"
SLICE = f"{GEOMETRY}/{SLICE_FOLDER_PREFIX}{{rho1}}"
SWEEP_FOLDER = "sweep"
SWEEP = f"{GEOMETRY}/{SWEEP_FOLDER}"
STUDIES = f"{RESULTS}/studies"
DERIVE_RECORD = "derive/derive.json"         # in a geometry's folder: the geometry that made it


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
    """A parameter of a stage: how its command-line text becomes the ``run()`` value, and where
    the workflow takes it from (``source``): ``wildcard`` (the job's wildcard of the same name),
    ``geometry`` (the job's geometry as JSON), ``settings.X`` (the config setting ``X``), or the
    name of a function of the job's wildcards defined in the stage's wing of ``rules/``."""

    convert: Callable[[str], object] = str
    many: bool = False
    help: str = ""
    source: str = ""

    def fed(self, source: str) -> "Param":
        """The same parameter taken from ``source``."""
        return Param(self.convert, self.many, self.help, source)


@dataclass(frozen=True)
class Rule:
    """How the workflow runs a stage: ``rules/stages.smk`` makes one rule of each entry, with
    the stage's paths, its log and benchmark (:func:`log_path`), this message, the memory
    (MB; ``memory``: plus the mode rasters, ``raster``, or ``raster per slice`` of a panel) and
    runtime (minutes) the job may take, the outputs shown in the HTML report (``reports``:
    ``output -> (caption file, category, subcategory)``) and the outputs that are folders."""

    message: str
    mem_mb: int = 1000
    runtime: int = 10
    memory: str = ""
    reports: dict = field(default_factory=dict)
    directories: tuple = ()


@dataclass(frozen=True)
class Stage:
    """One stage: its module (with ``run()``), help, inputs (``name -> (stage, output)`` or
    ``(stage, output, expansion)`` for a list of files of that output: ``batches``, one per
    batch of the stage that makes them, or the name of a function of the job's wildcards in
    the stage's wing of ``rules/`` giving the wildcards of each file), outputs
    (``name -> path pattern``), parameters (``name -> Param``) and its rule (:class:`Rule`)."""

    module: str
    help: str
    inputs: dict[str, tuple] = field(default_factory=dict)
    outputs: dict[str, str] = field(default_factory=dict)
    params: dict[str, Param] = field(default_factory=dict)
    rule: Rule | None = None

    @property
    def wing(self) -> str:
        """The package of its module (``steps``, ``maps``, ``sweeps``, ``studies``): its wing
        of ``rules/`` holds what its rule needs beyond this entry."""
        return self.module.split(".")[0]

    def function(self, name: str) -> str:
        """The function of the module that runs stage ``name``: ``run`` for the stage named as
        its module, ``run_<name>`` for the other stages of a module (``sweeps.sweep`` runs
        ``sweep_Q``, ``sweep_batch`` and ``sweep``)."""
        return "run" if self.module.rsplit(".", 1)[-1] == name else f"run_{name}"


GEO = Param(geometry, help="the geometry as JSON of its decimal text", source="geometry")
RHO1 = Param(rho1, help="the slice's rho1 (decimal text)", source="wildcard")
DIGITS = Param(int, help="decimal digits of the certified balls",
               source="settings.precision_digits")
ROUTE = Param(route_setting, help="paper (McAree's condition) or kernel (the kernel's tangency)",
              source="settings.route")
BATCH = Param(int, help="the batch's number", source="wildcard")
AT_SLICE = "{wildcards.geometry} rho1={wildcards.rho1}"        # in the messages


def _report(caption: str, category: str, subcategory: str | None = None) -> tuple:
    return (f"../report/{caption}.rst", category, subcategory)


SLICE_REPORT = "{geometry} rho1={rho1}"


def _derive(*names: str) -> dict[str, tuple]:
    return {n: ("derive", n) for n in names}


#: the sweeps' symbolic factors (rho1 a variable): Q and the other factors of the resultant
SWEEP_FACTORS = {"Q": ("sweep_Q", "Q"), "cofactors": ("sweep_Q", "cofactors")}


def _rho1_range(source: str) -> Param:
    """The ``from:to`` of a range of rho1, read from the config by the function ``source``."""
    return Param(decimal_range, help="from:to", source=source)


def _study_files(study: str, **names: str) -> dict[str, str]:
    """Outputs of a study, by key, in its folder ``results/studies/STUDY/``."""
    return {key: f"{STUDIES}/{study}/{name}" for key, name in names.items()}


def _range_params(interval: str, digits: str) -> dict[str, Param]:
    """The parameters of a stage over a range of rho1: the geometry, the range (the config
    function ``interval``) and the precision (the setting ``digits``)."""
    return {"geometry": GEO, "rho1_range": _rho1_range(interval), "digits": DIGITS.fed(digits)}


STAGES: dict[str, Stage] = {
    # the paper's algorithm, Section 4.2, steps 1-7
    "derive": Stage(
        "steps.derive", "derive F1, E1, J, K and the direct kinematics (equations (1)-(17))",
        outputs={**{n: f"{DERIVE}/{n}.poly" for n in ("F1", "E1", "J", "K", "K2", "DK")},
                 "equations": f"{DERIVE}/equations.txt",
                 "sidecar": f"{GEOMETRY}/{DERIVE_RECORD}"},
        params={"geometry": GEO},
        rule=Rule("derive: F1 (16), E1 (17), the kernel-route pair and the direct kinematics of "
                  "{wildcards.geometry}")),
    "resultant": Stage(
        "steps.resultant", "Res_a of the route's pair at rho1 (step 4)",
        inputs=_derive("F1", "E1", "J", "K"),
        outputs={"poly": f"{SLICE}/resultant.poly", "sidecar": f"{SLICE}/resultant.json"},
        params={"rho1": RHO1, "method": ROUTE},
        rule=Rule(f"resultant: Res_a eliminating tan(alpha/2), {AT_SLICE} ({{params.method}} route)")),
    "factor": Stage(
        "steps.factor", "the factorisation (18) and Q",
        inputs={"resultant": ("resultant", "poly")},
        outputs={"table": f"{SLICE}/factors.csv", "Q": f"{SLICE}/Q.poly",
                 "sidecar": f"{SLICE}/factors.json"},
        params={"method": ROUTE},
        rule=Rule(f"factor: the factorisation (18) and Q, {AT_SLICE}")),
    "roots": Stage(
        "steps.roots", "certified real roots of Q at the exact h (step 5)",
        inputs={"Q": ("factor", "Q")},
        outputs={"table": f"{SLICE}/roots.csv", "sidecar": f"{SLICE}/roots.json"},
        params={"geometry": GEO, "digits": DIGITS, "method": ROUTE},
        rule=Rule(f"roots: certified real roots of Q at the exact h, {AT_SLICE}")),
    "backsub": Stage(
        "steps.backsub", "alpha for each root of Q and the cusp condition (steps 5'-6')",
        inputs={**_derive("F1", "E1", "J", "K"), "Q": ("factor", "Q"),
                "roots": ("roots", "table")},
        outputs={"table": f"{SLICE}/couples.csv", "sidecar": f"{SLICE}/couples.json"},
        params={"geometry": GEO, "rho1": RHO1, "digits": DIGITS, "method": ROUTE},
        rule=Rule(f"backsub: alpha for each root of Q and the E1 test, {AT_SLICE}")),
    "cusps": Stage(
        "steps.cusps", "the triple-solution check (step 7)",
        inputs={"couples": ("backsub", "table"), "roots": ("roots", "table"),
                **_derive("DK", "F1", "E1", "J", "K", "K2"), "Q": ("factor", "Q")},
        outputs={"cusps": f"{SLICE}/cusps.csv", "rejected": f"{SLICE}/rejected.csv",
                 "completeness": f"{SLICE}/completeness.csv", "sidecar": f"{SLICE}/cusps.json"},
        params={"geometry": GEO, "rho1": RHO1, "digits": DIGITS, "method": ROUTE},
        rule=Rule(f"cusps: triple-solution check (step 7), {AT_SLICE}",
                  reports={"cusps": _report("cusps", "Slices", SLICE_REPORT)})),
    # the slice as a designer reads it (Figs. 3 and 4)
    "curves": Stage(
        "maps.curves", "trace the whole singular curve of a slice",
        inputs=_derive("F1"),
        outputs={"table": f"{SLICE}/curves.csv", "sidecar": f"{SLICE}/curves.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "tolerance": Param(decimal_or_auto, help="largest gap in the joint plane, or "
                                   "auto", source="curve_tolerance")},
        rule=Rule(f"curves: the whole singular curve F1 = 0, {AT_SLICE}")),
    "modes": Stage(
        "maps.modes", "assembly modes over the slice, per region and raster",
        inputs={"DK": ("derive", "DK"), "curves": ("curves", "table")},
        outputs={"modes": f"{SLICE}/modes.csv", "regions": f"{SLICE}/regions.csv",
                 "config_regions": f"{SLICE}/config_regions.csv",
                 "config_modes": f"{SLICE}/config_modes.csv", "sidecar": f"{SLICE}/modes.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "raster": Param(raster, help="JSON: box (or auto), resolution, "
                                "config_resolution", source="raster_settings")},
        rule=Rule(f"modes: assembly modes per region and raster, {AT_SLICE}", 500, memory="raster")),
    "figures": Stage(
        "maps.figures", "the joint and configuration-space figures of a slice",
        inputs={"modes": ("modes", "modes"), "config_regions": ("modes", "config_regions"),
                "config_modes": ("modes", "config_modes"), "curves": ("curves", "table"),
                "cusps": ("cusps", "cusps"), "DK": ("derive", "DK")},
        outputs={"joint_png": f"{SLICE}/joint.png", "joint_svg": f"{SLICE}/joint.svg",
                 "joint_pdf": f"{SLICE}/joint.pdf",
                 "config_png": f"{SLICE}/config.png", "config_svg": f"{SLICE}/config.svg",
                 "config_pdf": f"{SLICE}/config.pdf",
                 "sidecar": f"{SLICE}/figures.json"},
        params={"geometry": GEO, "rho1": RHO1},
        rule=Rule(f"figures: joint and configuration-space figures, {AT_SLICE}", 900,
                  memory="raster", reports={"joint_png": _report("joint", "Slices", SLICE_REPORT),
                                            "config_png": _report("config", "Slices", SLICE_REPORT)})),
    "table": Stage(
        "maps.table", "the certified cusps as a LaTeX table (the layout of the paper's Table 1)",
        inputs={"cusps": ("cusps", "cusps")},
        outputs={"tex": f"{SLICE}/cusps.tex", "sidecar": f"{SLICE}/table.json"},
        params={"rho1": RHO1},
        rule=Rule(f"table: the cusps of {AT_SLICE} as a LaTeX table")),
    "trajectory": Stage(
        "maps.trajectory", "a loop around a cusp: a change of assembly mode without singularity",
        inputs={"curves": ("curves", "table"), "cusps": ("cusps", "cusps"),
                "DK": ("derive", "DK")},
        outputs={"table": f"{SLICE}/trajectory_{{cusp}}.csv",
                 "contrast_table": f"{SLICE}/trajectory_{{cusp}}_contrast.csv",
                 "summary": f"{SLICE}/trajectory_{{cusp}}_summary.json",
                 "gif": f"{SLICE}/trajectory_{{cusp}}.gif",
                 **{f"{k}_{ext}": f"{SLICE}/trajectory_{{cusp}}_{k}.{ext}"
                    for k in ("joint", "config", "manipulator") for ext in ("png", "svg", "pdf")},
                 "sidecar": f"{SLICE}/trajectory_{{cusp}}.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "cusp": Param(str, help="the cusp's label", source="wildcard"),
                "radius": Param(decimal, help="radius of the loop (joint plane)",
                                source="trajectory_radius"),
                "contrast": Param(boolean, help="true: also a loop around no cusp",
                                  source="trajectory_contrast")},
        rule=Rule(f"trajectory: loop around cusp {{wildcards.cusp}}, {AT_SLICE}", reports={
            "joint_png": _report("trajectory", "Trajectories", SLICE_REPORT + " cusp {cusp}")})),
    "aspects": Stage(
        "maps.aspects", "the aspects of a slice: its singularity-free regions of (alpha, theta1), "
        "without and within leg strokes",
        inputs={"curves": ("curves", "table"), "regions": ("modes", "regions")},
        outputs={"table": f"{SLICE}/aspects.csv", "region_aspects": f"{SLICE}/aspects_regions.csv",
                 "png": f"{SLICE}/aspects.png", "svg": f"{SLICE}/aspects.svg",
                 "pdf": f"{SLICE}/aspects.pdf",
                 "sidecar": f"{SLICE}/aspects.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "limits": Param(json_value, help="JSON list of the strokes [lo, hi] to cut by",
                                source="connect_limits")},
        rule=Rule(f"aspects: singularity-free regions of {AT_SLICE}", 1500, 20,
                  reports={"png": _report("aspects", "Aspects", SLICE_REPORT)})),
    "connect": Stage(
        "maps.connect", "which assembly modes of a joint point are joined without singularity, "
        "within leg strokes, and by what motion",
        inputs={"curves": ("curves", "table")},
        outputs={"modes": f"{SLICE}/connect_modes.csv", "pairs": f"{SLICE}/connectivity.csv",
                 "joint_aspects": f"{SLICE}/aspects_joint.csv", "motions": f"{SLICE}/connect",
                 "png": f"{SLICE}/connect.png", "svg": f"{SLICE}/connect.svg",
                 "pdf": f"{SLICE}/connect.pdf",
                 "gif": f"{SLICE}/connect.gif", "sidecar": f"{SLICE}/connect.json"},
        params={"geometry": GEO, "rho1": RHO1,
                "points": Param(json_value, help="JSON list of the slice's connect entries "
                                "{rho2, rho3, limits, motion}", source="connect_points")},
        rule=Rule(f"connect: joining the assembly modes of {AT_SLICE}", 3000, 30,
                  reports={"png": _report("connect", "Aspects", SLICE_REPORT)},
                  directories=("motions",))),
    "panel": Stage(
        "maps.figures", "small multiples of slices (the paper's Fig. 5)",
        inputs={"modes": ("modes", "modes", "panel_slices"),
                "curves": ("curves", "table", "panel_slices"),
                "cusps": ("cusps", "cusps", "panel_slices")},
        outputs={"png": f"{GEOMETRY}/panel.png", "svg": f"{GEOMETRY}/panel.svg",
                 "pdf": f"{GEOMETRY}/panel.pdf",
                 "sidecar": f"{GEOMETRY}/panel.json"},
        params={"rho1": Param(rho1, many=True, help="the slices' rho1", source="panel_rho1"),
                "title": Param(str, help="the figure's title", source="panel_title")},
        rule=Rule("panel: small multiples of the slices of {wildcards.geometry} (the paper's Fig. 5)",
                  900, memory="raster per slice",
                  reports={"png": _report("panel", "Panels", "{geometry}")})),
    # rho1 symbolic: sweeps and critical values
    "sweep_Q": Stage(
        "sweeps.sweep", "Q(t, h, rho1) with rho1 symbolic, once per geometry",
        inputs=_derive("J", "K"),
        outputs={"Q": f"{SWEEP}/Q_symbolic.poly", "cofactors": f"{SWEEP}/cofactors_symbolic.poly",
                 "sidecar": f"{SWEEP}/Q_symbolic.json"},
        params={"geometry": GEO},
        rule=Rule("sweep: Q(t, h, rho1) with rho1 symbolic, {wildcards.geometry}")),
    "sweep_batch": Stage(
        "sweeps.sweep", "one batch of certified slices of a sweep",
        inputs={"Q": ("sweep_Q", "Q")},
        outputs={"table": f"{SWEEP}/batch_{{batch}}.csv", "cusps": f"{SWEEP}/cusps_{{batch}}.csv",
                 "sidecar": f"{SWEEP}/batch_{{batch}}.json"},
        params={"geometry": GEO,
                "rho1_range": Param(decimal_range, help="from:to:step", source="sweep_range"),
                "batch": BATCH, "batches": Param(int, source="settings.sweep_batches"),
                "digits": DIGITS.fed("sweep_digits")},
        rule=Rule("sweep: certified slices, batch {wildcards.batch} of {wildcards.geometry}",
                  runtime=60)),
    "critical": Stage(
        "sweeps.critical", "exact critical values of rho1, where the cusp count changes",
        inputs={**SWEEP_FACTORS, "completeness": ("completeness", "table")},
        outputs={"table": f"{GEOMETRY}/critical_rho1.csv",
                 "sidecar": f"{GEOMETRY}/critical_rho1.json"},
        params=_range_params("sweep_interval", "sweep_digits"),
        rule=Rule("critical: exact critical values of rho1 from the discriminant of Q, "
                  "{wildcards.geometry}", 2000, 30,
                  reports={"table": _report("critical", "Sweeps", "{geometry}")})),
    "completeness": Stage(
        "sweeps.completeness", "no cusp outside Q for every rho1 of a range, by proof",
        inputs={**SWEEP_FACTORS, **_derive("J", "K", "K2", "DK")},
        outputs={"table": f"{GEOMETRY}/completeness_rho1.csv",
                 "sidecar": f"{GEOMETRY}/completeness.json"},
        params=_range_params("proof_interval", "proof_digits"),
        rule=Rule("completeness: no cusp outside Q for every rho1 of the range, "
                  "{wildcards.geometry}", 2000, 30)),
    "sweep": Stage(
        "sweeps.sweep", "merge the batches of a sweep, draw the counts",
        inputs={"batches": ("sweep_batch", "table", "batches"),
                "batch_cusps": ("sweep_batch", "cusps", "batches"),
                "critical": ("critical", "table"), "completeness": ("completeness", "table")},
        outputs={"sweep": f"{GEOMETRY}/sweep.csv", "cusps": f"{GEOMETRY}/sweep_cusps.csv",
                 "png": f"{GEOMETRY}/sweep_counts.png", "svg": f"{GEOMETRY}/sweep_counts.svg",
                 "pdf": f"{GEOMETRY}/sweep_counts.pdf",
                 "sidecar": f"{GEOMETRY}/sweep.json"},
        rule=Rule("sweep: merge the batches of {wildcards.geometry}, draw the counts",
                  reports={"png": _report("sweep", "Sweeps", "{geometry}")})),
    "explorer": Stage(
        "maps.explorer", "one self-contained HTML page to explore a sweep: slices, cusps, "
        "modes, critical values",
        inputs={"sweep": ("sweep", "sweep"), "cusps": ("sweep", "cusps"),
                "critical": ("critical", "table"), **_derive("F1", "DK")},
        outputs={"html": f"{GEOMETRY}/explorer.html", "sidecar": f"{GEOMETRY}/explorer.json"},
        params={"geometry": GEO},
        rule=Rule("explorer: the HTML page of the sweep of {wildcards.geometry}", 1500, 20)),
    "surface": Stage(
        "maps.surface", "the joint-space singularity surface as a mesh (Fig. 6)",
        inputs={"F1": ("derive", "F1"), "cusps": ("sweep", "cusps")},
        outputs={"ply": f"{GEOMETRY}/surface.ply", "cusp_curve": f"{GEOMETRY}/cusp_curve.csv",
                 "png": f"{GEOMETRY}/surface.png", "sidecar": f"{GEOMETRY}/surface.json"},
        params={"geometry": GEO, "rho1_range": Param(decimal_range, help="from:to:step",
                                                     source="surface_range")},
        rule=Rule("surface: the joint-space singularity surface of {wildcards.geometry} as a mesh "
                  "(Fig. 6)", 2000, 30, reports={"png": _report("surface", "Sweeps", "{geometry}")})),
    # studies over many geometries
    "conjecture_batch": Stage(
        "studies.conjecture", "the paper's conjecture on every factor of the resultant, a batch",
        outputs=_study_files("conjecture", table="batch_{batch}.csv",
                             sidecar="batch_{batch}.json"),
        params={**{k: Param(int, source=f"settings.conjecture.{k}")
                   for k in ("seed", "geometries", "slices")},
                "batch": BATCH, "batches": Param(int, source="settings.conjecture.batches"),
                "digits": DIGITS.fed("settings.conjecture.digits")},
        rule=Rule("conjecture: every factor of the resultant, batch {wildcards.batch}", 1500,
                  120)),
    "conjecture": Stage(
        "studies.conjecture", "merge a conjecture study, print its verdict",
        inputs={"batches": ("conjecture_batch", "table", "batches")},
        outputs=_study_files("conjecture", table="factors.csv", exceptions="exceptions.csv",
                             verdict="verdict.txt", sidecar="factors.json"),
        params={"seed": Param(int, source="settings.conjecture.seed")},
        rule=Rule("conjecture: merge the study and print its verdict",
                  reports={"table": _report("conjecture", "Studies")})),
    "max_cusps_batch": Stage(
        "studies.max_cusps", "the maximum cusp count of geometries, a batch",
        outputs=_study_files("max_cusps", table="batch_{batch}.csv",
                             sidecar="batch_{batch}.json"),
        params={"seed": Param(int, source="settings.max_cusps.seed"),
                "geometries": Param(int, source="settings.max_cusps.geometries"),
                "include": Param(geometries, help="named geometries as a JSON list",
                                 source="included_geometries"),
                "rho1_range": _rho1_range("max_cusps_range"),
                "batch": BATCH, "batches": Param(int, source="settings.max_cusps.batches"),
                "digits": DIGITS.fed("settings.max_cusps.digits")},
        rule=Rule("max-cusps: every count interval of rho1 for the geometries of batch "
                  "{wildcards.batch}", 3000, 120)),
    "max_cusps": Stage(
        "studies.max_cusps", "merge a maximum-cusp study, prove and draw its maxima",
        inputs={"batches": ("max_cusps_batch", "table", "batches")},
        outputs=_study_files("max_cusps", table="max_cusps.csv", cusps="proving_cusps.csv",
                             verdict="verdict.txt", sidecar="max_cusps.json",
                             figures="figures"),
        params={"include": Param(geometries, help="named geometries as a JSON list",
                                 source="included_geometries"),
                "digits": DIGITS},
        rule=Rule("max-cusps: merge the study, prove and draw the slices of the maximum", 2000,
                  30, reports={"table": _report("max_cusps", "Studies")},
                  directories=("figures",))),
    # design: joint limits free of singularity (the paper's Section 5, Fig. 6)
    "joint_limits": Stage(
        "design.joint_limits", "the largest singularity-free cube, box or common stroke of the "
        "joint space, proved from both sides",
        inputs=_derive("DK"),
        outputs={"table": f"{GEOMETRY}/joint_limits.csv", "png": f"{GEOMETRY}/joint_limits.png",
                 "svg": f"{GEOMETRY}/joint_limits.svg", "pdf": f"{GEOMETRY}/joint_limits.pdf",
                 "sidecar": f"{GEOMETRY}/joint_limits.json"},
        params={"geometry": GEO,
                "entries": Param(json_value, help="JSON list of the geometry's joint_limits "
                                 "entries {shape, point, from, to, tolerance}",
                                 source="joint_limits_entries")},
        rule=Rule("joint limits: singularity-free boxes of the joint space of "
                  "{wildcards.geometry}", 3000, 30,
                  reports={"png": _report("joint_limits", "Design", "{geometry}")})),
}


def log_path(stage: str, kind: str = "logs") -> str:
    """The log (``kind = "logs"``) or benchmark (``"benchmarks"``) of a stage's jobs: beside
    its results, one per job (``logs/rho1_{rho1}/cusps.log``, ``logs/sweep_batch_{batch}.log``,
    ``results/studies/logs/...`` for the studies).

    >>> log_path("trajectory"), log_path("sweep_batch", "benchmarks")
    ('results/{geometry}/logs/rho1_{rho1}/trajectory_{cusp}.log', 'results/{geometry}/benchmarks/sweep_batch_{batch}.tsv')
    """
    outs = list(STAGES[stage].outputs.values())
    base = STUDIES if all(p.startswith(STUDIES) for p in outs) else GEOMETRY
    sub = "rho1_{rho1}/" if any("{rho1}" in p for p in outs) else ""
    suffix = "".join(f"_{{{w}}}" for w in ("cusp", "batch") if any(f"{{{w}}}" in p for p in outs))
    return f"{base}/{kind}/{sub}{stage}{suffix}.{'log' if kind == 'logs' else 'tsv'}"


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

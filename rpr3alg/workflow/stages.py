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
DESIGN_MAP = f"{RESULTS}/design/{{design}}"    # a design map's folder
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
DESIGN_MAP_ENTRY = Param(json_value, help="the design map as JSON (its base geometry, varied "
                         "parameters, range of rho1, tolerance, digits; exact text)",
                         source="design_map_entry")
DESIGN_MAP_BATCHES = Param(int, help="the jobs the map's designs (and its boundaries) are "
                           "split into", source="design_map_batches")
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
    "record_batch": Stage(
        "studies.record", "the record search's starts and climb, a batch",
        outputs=_study_files("record", table="batch_{batch}.csv", sidecar="batch_{batch}.json"),
        params={**{k: Param(int, source=f"settings.record.{k}")
                   for k in ("seed", "starts", "designs", "minutes", "slices")},
                "include": Param(geometries, help="named start geometries as a JSON list",
                                 source="record_geometries"),
                "rho1_range": _rho1_range("record_range"),
                "step": Param(decimal, help="first step of the climb, in units of d1",
                              source="settings.record.step"),
                "batch": BATCH, "batches": Param(int, source="settings.record.batches"),
                "digits": DIGITS.fed("settings.record.digits")},
        rule=Rule("record: starts and climb of batch {wildcards.batch}", 3000, 125)),
    "record": Stage(
        "studies.record", "merge the record search, prove and draw its best slice",
        inputs={"batches": ("record_batch", "table", "batches")},
        outputs=_study_files("record", table="designs.csv", cusps="proving_cusps.csv",
                             verdict="verdict.txt", png="best_slice.png", svg="best_slice.svg",
                             pdf="best_slice.pdf", sidecar="record.json"),
        params={"rho1_range": _rho1_range("record_range"),
                "digits": DIGITS.fed("settings.record.digits")},
        rule=Rule("record: merge the search, prove and draw its best slice", 3000, 30,
                  reports={"png": _report("record", "Studies")})),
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
    # design maps: the maximum cusps of a family of designs (one or two parameters varied)
    "design_map_batch": Stage(
        "design.design_map", "the maximum cusp count of the designs of a design map, a batch",
        outputs={"table": f"{DESIGN_MAP}/batches/grid_{{batch}}.csv",
                 "sidecar": f"{DESIGN_MAP}/batches/grid_{{batch}}.json"},
        params={"design_map": DESIGN_MAP_ENTRY, "batch": BATCH, "batches": DESIGN_MAP_BATCHES},
        rule=Rule("design map {wildcards.design}: the designs of batch {wildcards.batch}",
                  3000, 240)),
    "design_map_boundaries": Stage(
        "design.design_map", "the boundaries between neighbouring designs of a design map "
        "whose counts differ, by bisection, a batch",
        inputs={"grid": ("design_map_batch", "table", "batches")},
        outputs={"table": f"{DESIGN_MAP}/batches/boundaries_{{batch}}.csv",
                 "sidecar": f"{DESIGN_MAP}/batches/boundaries_{{batch}}.json"},
        params={"design_map": DESIGN_MAP_ENTRY, "batch": BATCH, "batches": DESIGN_MAP_BATCHES},
        rule=Rule("design map {wildcards.design}: the boundaries of batch {wildcards.batch}",
                  3000, 240)),
    "design_map": Stage(
        "design.design_map", "merge a design map: the table, its boundaries, the figure and the "
        "verdict",
        inputs={"grid": ("design_map_batch", "table", "batches"),
                "boundaries": ("design_map_boundaries", "table", "batches")},
        outputs={"table": f"{DESIGN_MAP}/map.csv", "boundaries_table":
                 f"{DESIGN_MAP}/boundaries.csv", "png": f"{DESIGN_MAP}/map.png",
                 "svg": f"{DESIGN_MAP}/map.svg", "pdf": f"{DESIGN_MAP}/map.pdf",
                 "sidecar": f"{DESIGN_MAP}/map.json"},
        params={"design_map": DESIGN_MAP_ENTRY},
        rule=Rule("design map {wildcards.design}: merge the designs and boundaries, draw the "
                  "map", 2000, 30, reports={"png": _report("design_map", "Design",
                                                           "{design}")})),
}


def log_path(stage: str, kind: str = "logs") -> str:
    """The log (``kind = "logs"``) or benchmark (``"benchmarks"``) of a stage's jobs: beside
    its results, one per job (``logs/rho1_{rho1}/cusps.log``, ``logs/sweep_batch_{batch}.log``,
    ``results/studies/logs/...`` for the studies).

    >>> log_path("trajectory"), log_path("sweep_batch", "benchmarks")
    ('results/{geometry}/logs/rho1_{rho1}/trajectory_{cusp}.log', 'results/{geometry}/benchmarks/sweep_batch_{batch}.tsv')
    """
    outs = list(STAGES[stage].outputs.values())
    base = next((b for b in (STUDIES, DESIGN_MAP) if all(p.startswith(b) for p in outs)),
                GEOMETRY)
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


# --- what each output holds: the artifact reference of the docs is generated from this ------

@dataclass(frozen=True)
class Artifact:
    """What an output holds (``meaning``) and, for a table, its columns in file order
    (``columns``: ``(name, meaning)`` pairs). The docs' artifact reference is made of these
    (:func:`rpr3alg.docs.artifact_reference`); a test checks the columns against the files."""

    meaning: str
    columns: tuple[tuple[str, str], ...] = ()


def _cols(text: str) -> tuple[tuple[str, str], ...]:
    """Columns written one a line, ``name: meaning``."""
    return tuple((n.strip(), m.strip()) for n, _, m in
                 (line.partition(":") for line in text.strip().splitlines() if line.strip()))


_GEO_COLS = """
A2x: the base joint A2 = (A2x, 0) (exact decimal text)
A3x: the base joint A3 = (A3x, A3y), x
A3y: A3, y
d1: the platform side d1
d2: the platform side d2
d3: the platform side d3"""

_ASPECT_COLS = """
limits: the stroke set: none, or the strokes [rho_min, rho_max] of the moving legs
aspect: the aspect's number within its stroke set
det_sign: the sign of det d(rho2, rho3)/d(alpha, theta1) on the aspect
boxes: boxes of the subdivision in the aspect
free_boxes: of which proved free
size_lower: proved lower bound of its area (degrees squared; cubic in joint space)
size_upper: proved upper bound of its area
pieces: pieces of its free boxes (1 when connected is proved)
connected: proved when the aspect is proved connected
separated: proved when a wall of blocked boxes separates it from every other aspect
rho1: rho1 of the certified interior point (exact)
alpha: alpha of the interior point (exact, radians)
theta1: theta1 of the interior point (exact, radians)
alpha_deg: alpha of the interior point (degrees, display)
theta1_deg: theta1 of the interior point (degrees, display)
rho2: rho2 of its image in the joint slice
rho3: rho3 of its image
det_bound: proved lower bound of abs(det) at the interior point
finest_box_deg: the finest box side of the subdivision (degrees)
count: the slice's number of aspects in this stroke set
count_proved: true when that count is a theorem, false when it is a lower bound
layers: the rho1 layers of the subdivision (joint motion), empty for a slice"""

_MOTION_COLS = """
rho1: leg length rho1 (display)
rho2: leg length rho2
rho3: leg length rho3
alpha_deg: the platform's angle alpha (degrees)
theta1_deg: the first leg's angle theta1 (degrees)
B1x: platform vertex B1, x
B1y: B1, y
B2x: B2, x
B2y: B2, y
B3x: B3, x
B3y: B3, y
det: det d(rho2, rho3)/d(alpha, theta1) at the point (float)"""

_SWEEP_CUSP_COLS = """
rho1: the slice (exact decimal text)
cusp: its label within the slice (A, B, ... by theta1)
alpha_deg: alpha of the cusp (degrees, 17 digits)
theta1_deg: theta1 (degrees)
rho2: rho2 of the cusp in the joint slice
rho3: rho3 of the cusp
radius: largest ball radius of the row"""

_SWEEP_COLS = """
rho1: the slice (exact decimal text)
cusps: its certified number of cusps (empty when no route decided it)
route: the route that certified it, or why none did"""

_CONJECTURE_COLS = """
pair: the geometry-slice pair's number
geometry: the geometry's name""" + _GEO_COLS + """
rho1: the slice
factor: the factor's number in the resultant's factorisation
degree_t: its degree in t = tan(theta1/2)
degree_h: its degree in the altitude h
multiplicity: its exponent in (18)
is_Q: true for the degree-24 factor Q
real_roots: its real roots at the exact h
candidates: roots of F1 over them whose E1 enclosure contains 0
certified_common: of which certified common roots of F1 and E1
zero_leg: candidates with a leg of length 0 (outside the joint space)
cusps: candidates proved triple (Pellet's test)
not_cusps: candidates proved not triple
undecided: candidates left undecided
shared_with_Q: roots shared with Q
cusp_theta1_deg: theta1 of its cusps (degrees)
complete: proved / not proved: the slice's completeness proof
note: what else the batch says about the row"""

_MAX_CUSPS_COLS = """
geometry: the geometry's name""" + _GEO_COLS + """
rho1_from: the range's lower end
rho1_to: its upper end
intervals: intervals of constant cusp count visited
critical_values: the exact critical values in the range
primes: primes of the multi-modular discriminant
max_cusps: the largest cusp count over the range
best_rho1_lo: lower end of the interval reaching it
best_rho1_hi: its upper end
best_rho1: the certified slice inside it
counts_seen: every count met over the range
complete: whether the counts are complete by proof over the range"""

_DESIGN_MAP_COLS = """
i: the design's index along the first varied parameter
j: its index along the second (a map of two)
PARAM: each varied parameter's value (exact text, p/q), in the order of vary
PARAM_float: the same as a float (display)
status: analysed, hole (not a manipulator) or failed
max_cusps: the largest cusp count of the slices in the range (proved from the exact critical values)
rho1_lo: lower end of the widest interval of rho1 where it holds
rho1_hi: its upper end
best_rho1: a short decimal inside that interval
cuspidal: true when some slice of the range has a cusp
complete: the range proof's verdict (no cusp outside Q)
counts_seen: every count met over the range
intervals: intervals of constant count visited
critical_values: exact critical values in the range
note: why a design is a hole or failed, or what its analysis reduced (degenerate)"""

_BOUNDARY_COLS = """
i: the lower design's index along the first axis
j: along the second
parameter: the varied parameter the bracket lies on
lo: the bracket's lower end (exact, p/q)
hi: its upper end
lo_float: lo as a float
hi_float: hi as a float
class_lo: the certified class at lo (a count, or hole)
class_hi: the certified class at hi
bisections: the analyses the bracket took
status: located, or undecided (and why, in note)
note: a third count met inside, or why undecided"""

_RECORD_COLS = """
batch: the batch that tried the design
design: its name
phase: start (a random or named design) or climb
parent: the design it was moved from
A2x: the base joint A2 = (A2x, 0)
A3x: A3, x
A3y: A3, y
d1: the platform side d1 (held by the climb: the scale)
d2: d2
d3: d3
rho1: the slice tried
cusps: its certified cusp count
surrogate: count plus a term in [0, 1) from the nearest complex root pair of Q
accepted: whether the climb moved to it
step: the climb's step (units of d1)"""

_SLICE_CSV = "the slice's folder"
_FIGURE = "the figure"

#: stage -> output -> Artifact; the sidecars share one entry (``SIDECAR``), and a figure's
#: formats one entry of its stem (``joint`` for ``joint_png``, ``joint_svg``, ``joint_pdf``)
SIDECAR = Artifact("the sidecar (JSON): stage, parameters, versions, checksums, summary")
FIGURE_FORMATS = ("png", "svg", "pdf")
ARTIFACTS: dict[str, dict[str, Artifact]] = {
    "derive": {
        "F1": Artifact("the singularity condition (16) in a = tan(alpha/2), t = tan(theta1/2), h "
                       "and rho1: exact rational coefficients, one term per line, after a header "
                       "of variables, degrees and term count"),
        "E1": Artifact("McAree's cusp condition (17), as F1.poly"),
        "J": Artifact("the kernel route's pair: J, the Jacobian determinant of "
                      "(rho2^2, rho3^2) on the torus"),
        "K": Artifact("the kernel route's pair: K, the derivative of J along the vector "
                      "orthogonal to the Jacobian's first row"),
        "K2": Artifact("K2, the same with the second row (the completeness proof)"),
        "DK": Artifact("the direct kinematics: degree 6 in tan(alpha/2) for squared leg "
                       "lengths R1, R2, R3"),
        "equations": Artifact("the symbolic derivation, equations (1) to (13), printed"),
    },
    "resultant": {"poly": Artifact("Res_a(F1, E1) (or Res_a(J, K), route kernel) in "
                                   "t = tan(theta1/2) and h, exact")},
    "factor": {
        "table": Artifact("the factorisation (18) of the resultant", _cols("""
            factor: the factor's number
            degree_t: its degree in t
            degree_h: its degree in h
            multiplicity: its exponent
            terms: its number of terms
            is_Q: true for the degree-24 factor Q
            polynomial: the factor, exact""")),
        "Q": Artifact("the factor Q (degree 24 in t), exact"),
    },
    "roots": {"table": Artifact("the certified real roots of Q at the exact altitude h",
                                _cols("""
            root: the root's number, by theta1
            theta1_deg: theta1 (degrees, display)
            theta1_radius: radius of the ball of theta1
            multiplicity: the root's multiplicity in Q
            t: the ball of t = tan(theta1/2), radius below 10^-precision_digits"""))},
    "backsub": {"table": Artifact("every root alpha of F1 over each root of Q and the E1 test "
                                  "(steps 5'-6')", _cols("""
            root: the root of Q (roots.csv)
            candidate: the root of F1(., t_i), by number
            real: whether it is real (proved)
            alpha_deg: alpha (degrees, display)
            E1_contains_0: whether the ball of E1 at the couple contains 0
            verdict: couple (the common root of F1 and E1) or excluded
            method: enclosure, or exact gcd for a root decided over the number field
            chart: the chart of the torus (tan-half, 1/a, a+90)
            a: the ball of a = tan(alpha/2) in that chart
            E1: the ball of E1 at the candidate"""))},
    "cusps": {
        "cusps": Artifact("the certified cusps (the paper's Table 1)", _cols("""
            cusp: label A, B, ... in the order of theta1
            alpha_deg: alpha (degrees, 17 digits)
            theta1_deg: theta1 (degrees)
            rho2: rho2 of the cusp in the joint slice
            rho3: rho3 of the cusp
            radius: largest ball radius of the row
            multiplicity: 3, a triple direct-kinematic solution (Pellet's test)
            disk_radius: the radius of Pellet's disk
            alpha_ball: the ball of alpha (radians)
            theta1_ball: the ball of theta1
            rho2_ball: the ball of rho2
            rho3_ball: the ball of rho3
            factor: the factor of the resultant it lies on (Q, or another found by the proof)""")),
        "rejected": Artifact("the candidates rejected", _cols("""
            root: the root of Q
            candidate: the couple's candidate
            alpha_deg: alpha (degrees)
            theta1_deg: theta1 (degrees)
            stage: the stage that rejected it
            reason: why""")),
        "completeness": Artifact("the slice's completeness proof: every place outside Q where "
                                 "a cusp could lie, and how it was decided", _cols("""
            candidate: the place (a factor of Res_a(J, K), a circle at 180 degrees, a root of Q)
            where: where on the torus
            decided: how it was decided
            cusps: cusps found there
            verdict: excluded, cusp, or undecided""")),
    },
    "curves": {"table": Artifact("the whole singular curve F1 = 0, traced by continuation, in "
                                 "order along each branch", _cols("""
            branch: the branch's number
            point: the point's number along it
            closed: whether the branch closes on the torus
            alpha_deg: alpha (degrees)
            theta1_deg: theta1 (degrees)
            rho2: its image in the joint slice, rho2 (9)
            rho3: rho3 (9)"""))},
    "modes": {
        "modes": Artifact("the raster of the joint slice: assembly modes per pixel (a slice far "
                          "from 0 adds rho2_offset, rho3_offset from the box's origin)", _cols("""
            rho2: the pixel's rho2
            rho3: the pixel's rho3
            modes: its number of assembly modes (0, 2, 4, 6)""")),
        "regions": Artifact("each region of the joint slice with its certified count",
                            _cols("""
            region: the region's number
            modes: its certified number of assembly modes, at the sample point
            pixels: its pixels in the raster
            sample_rho2: the exact interior sample point, rho2
            sample_rho3: rho3
            sample_rho2_display: the sample point as a float, rho2
            sample_rho3_display: rho3
            raster_count_agreed: whether the raster's float count agrees with the certified""")),
        "config_modes": Artifact("the raster of the torus (alpha, theta1)", _cols("""
            alpha_deg: the pixel's alpha (degrees)
            theta1_deg: its theta1 (degrees)
            modes: the number of assembly modes of its joint point""")),
        "config_regions": Artifact("each region of the torus with its certified count", _cols("""
            region: the region's number
            modes: its certified number of assembly modes
            pixels: its pixels
            alpha_deg: its sample point, alpha (degrees)
            theta1_deg: theta1 (degrees)
            raster_count_agreed: whether the raster's count agrees with the certified""")),
    },
    "figures": {"joint": Artifact("the joint slice (rho2, rho3), the paper's Fig. 4: regions "
                                  "shaded by mode count, singular curves, cusps labelled"),
                "config": Artifact("the torus (alpha, theta1), the paper's Fig. 3, with the "
                                   "mode counts")},
    "table": {"tex": Artifact("the cusps as a LaTeX table in the layout of Table 1 (on request: "
                              "snakemake --cores 1 results/paper/rho1_14.98/cusps.tex)")},
    "trajectory": {
        "table": Artifact("the loop around the cusp, point by point: a change of assembly mode "
                          "without singularity", _cols("s: the loop's parameter, 0 to 1"
                                                       + _MOTION_COLS)),
        "contrast_table": Artifact("a loop of the same radius around no cusp (it crosses the "
                                   "curve twice and gives the start back); empty without one",
                                   _cols("s: the loop's parameter, 0 to 1" + _MOTION_COLS)),
        "summary": Artifact("the loop's summary: start and end modes, the determinant's "
                            "minimum, the contrast loop's"),
        "gif": Artifact("the loop as an animation of the manipulator"),
        "joint": Artifact("the loop in the joint slice"),
        "config": Artifact("the loop on the torus (alpha, theta1)"),
        "manipulator": Artifact("the manipulator at the loop's start and end"),
    },
    "aspects": {
        "table": Artifact("the aspects of the slice, per stroke set (none first)",
                          _cols(_ASPECT_COLS)),
        "region_aspects": Artifact("each region of regions.csv and stroke set: the aspects of "
                                   "its modes", _cols("""
            limits: the stroke set
            region: the region of regions.csv
            rho2: its exact sample point, rho2
            rho3: rho3
            rho2_display: the sample point as a float, rho2
            rho3_display: rho3
            modes: its number of assembly modes
            within_limits: whether the point is inside the strokes
            aspects: the aspect of each mode (? for one not located)""")),
        "figure": Artifact("each aspect in its colour on the torus, the refined boxes outlined"),
    },
    "connect": {
        "modes": Artifact("the certified assembly modes of each joint point", _cols("""
            point: the connect entry's number
            motion: slice (rho1 fixed) or joint (all legs move)
            limits: the strokes
            rho1: the joint point, rho1
            rho2: rho2
            rho3: rho3
            mode: the mode's number
            alpha: the ball of alpha (radians)
            theta1: the ball of theta1
            alpha_deg: alpha (degrees)
            theta1_deg: theta1 (degrees)
            det_sign: the sign of the determinant at the mode
            aspect: the aspect it belongs to""")),
        "pairs": Artifact("for every pair of modes of a point: joined or not", _cols("""
            point: the connect entry's number
            motion: slice or joint
            mode_i: the first mode
            mode_j: the second mode
            connected: yes (with a motion), no (a proof) or undecided (the budget ran out)
            aspect_i: the aspect of mode i
            aspect_j: the aspect of mode j
            min_abs_det: proved lower bound of abs(det) along the motion
            path: the motion's file under connect/
            reason: why no (the wall's size, opposite signs), or what was not settled
            boxes: boxes of the subdivision
            evaluations: box evaluations spent""")),
        "joint_aspects": Artifact("for motion: joint points, the aspects of the manipulator in "
                                  "(rho1, alpha, theta1) within the strokes",
                                  _cols("point: the connect entry's number\n" + _ASPECT_COLS)),
        "motions": Artifact("a folder: connect_{k}_{i}_{j}.csv, the motion from mode i to mode j "
                            "of point k, vertex by vertex, re-verifiable from the file alone",
                            _cols("step: the vertex's number" + _MOTION_COLS + """
            rho1_exact: the vertex, rho1 (exact)
            alpha_exact: alpha (exact, radians)
            theta1_exact: theta1 (exact, radians)
            det_bound: proved lower bound of abs(det) on the segment to the next vertex""")),
        "figure": Artifact("the first motion in the slice and on the torus"),
        "gif": Artifact("the first motion as an animation"),
    },
    "panel": {"figure": Artifact("small multiples of slices (the paper's Fig. 5)")},
    "sweep_Q": {
        "Q": Artifact("Q(t, h, rho1) with rho1 symbolic, exact"),
        "cofactors": Artifact("the other factors of the resultant, rho1 symbolic"),
    },
    "sweep_batch": {
        "table": Artifact("one batch of the sweep's slices", _cols(_SWEEP_COLS)),
        "cusps": Artifact("every cusp of the batch's slices", _cols(_SWEEP_CUSP_COLS)),
    },
    "critical": {"table": Artifact("every rho1 of the range where the cusp count changes, from "
                                   "the exact discriminant of Q", _cols("""
            rho1_lo: the enclosure's lower end (30 decimals, outward)
            rho1_hi: its upper end
            cusps_before: the cusp count just below
            cusps_after: the cusp count just above
            width: the enclosure's width
            kind: discriminant, leading coefficient, or meeting of Q with another factor"""))},
    "completeness": {"table": Artifact("the values of rho1 where the exact tests cannot exclude "
                                       "a cusp outside Q, each decided at that rho1; the verdict "
                                       "is in the sidecar", _cols("""
            rho1: the value (exact decimal text of the ball's centre)
            rho1_ball: its ball
            where: where on the torus
            condition: the polynomial whose root it is
            decided: how it was decided
            cusps_outside_Q: cusps found outside Q there
            verdict: excluded, cusp of Q, or undecided"""))},
    "sweep": {
        "sweep": Artifact("a certified slice per step of the sweep", _cols(_SWEEP_COLS)),
        "cusps": Artifact("every cusp of every slice of the sweep", _cols(_SWEEP_CUSP_COLS)),
        "figure": Artifact("the cusp count over the sweep with the critical values"),
    },
    "explorer": {"html": Artifact("one self-contained page (no network) to explore the sweep: "
                                  "slices, cusps, regions, counts, the manipulator at a click")},
    "surface": {
        "ply": Artifact("the joint-space singularity surface (the paper's Fig. 6), ASCII PLY, "
                        "vertices (rho1, rho2, rho3) stitched from the traced curves"),
        "cusp_curve": Artifact("the curve of the cusps over the sweep", _cols("""
            chain: the chain's number
            rho1: the cusp's rho1
            rho2: its rho2
            rho3: its rho3""")),
        "figure": Artifact("rendered views of the surface"),
    },
    "conjecture_batch": {"table": Artifact("one row per factor of each geometry-slice pair of "
                                           "the batch", _cols(_CONJECTURE_COLS))},
    "conjecture": {
        "table": Artifact("one row per factor of every pair of the study",
                          _cols(_CONJECTURE_COLS)),
        "exceptions": Artifact("the rows where a factor other than Q gives a genuine cusp or Q "
                               "a false one", _cols(_CONJECTURE_COLS)),
        "verdict": Artifact("the one-line verdict: the pairs proved"),
    },
    "max_cusps_batch": {"table": Artifact("one row per geometry of the batch",
                                          _cols(_MAX_CUSPS_COLS))},
    "max_cusps": {
        "table": Artifact("one row per geometry: its largest cusp count, no slice stepped over",
                          _cols(_MAX_CUSPS_COLS)),
        "cusps": Artifact("the cusps of the best slices, re-proved by the exact pipeline",
                          _cols("""
            geometry: the geometry's name
            rho1: its best slice
            cusp: the cusp's label
            alpha_deg: alpha (degrees)
            theta1_deg: theta1 (degrees)
            rho2: rho2
            rho3: rho3
            multiplicity: 3
            rho2_ball: the ball of rho2
            rho3_ball: the ball of rho3""")),
        "verdict": Artifact("the one-line verdict: the maximum and where"),
        "figures": Artifact("a folder: the figures of the geometries reaching the maximum"),
    },
    "joint_limits": {
        "table": Artifact("one row per joint_limits entry: the proved singularity-free box",
                          _cols("""
            entry: the entry's number
            shape: cube, box or stroke
            rho1_min: the box, rho1 lower end
            rho1_max: rho1 upper end
            rho2_min: rho2 lower end
            rho2_max: rho2 upper end
            rho3_min: rho3 lower end
            rho3_max: rho3 upper end
            r_lo: proved half-width: no singular point within it
            r_hi: half-width reached by a certified singular point (a witness)
            modes: assembly modes inside the box (the same at every point)
            proof: what stopped the box (the surface, or the searched range)
            rho1_min_exact: rho1_min, exact decimal text
            rho1_max_exact: rho1_max, exact
            rho2_min_exact: rho2_min, exact
            rho2_max_exact: rho2_max, exact
            rho3_min_exact: rho3_min, exact
            rho3_max_exact: rho3_max, exact
            r_lo_exact: r_lo, exact
            r_hi_exact: r_hi, exact
            optimum: global, or local for a grown box
            note: what else to know""")),
        "figure": Artifact("each box inside the singularity surface, with its three mid-slices"),
    },
    "design_map_batch": {"table": Artifact("the designs of the batch, as rows of map.csv",
                                           _cols(_DESIGN_MAP_COLS))},
    "design_map_boundaries": {"table": Artifact("the boundaries of the batch, as rows of "
                                                "boundaries.csv", _cols(_BOUNDARY_COLS))},
    "design_map": {
        "table": Artifact("one row per design of the grid (the first axis slowest): its "
                          "largest cusp count over the range, proved, or why it is a hole",
                          _cols(_DESIGN_MAP_COLS)),
        "boundaries_table": Artifact("one row per pair of neighbouring designs that differ: the "
                                     "bracket of the change, both ends certified",
                                     _cols(_BOUNDARY_COLS)),
        "figure": Artifact("the design plane (or line) coloured by the maximum cusps, "
                           "non-cuspidal designs hatched, holes grey, the base design starred"),
    },
    "record_batch": {"table": Artifact("the designs the batch tried, one row each",
                                       _cols(_RECORD_COLS))},
    "record": {
        "table": Artifact("every design the search tried", _cols(_RECORD_COLS)),
        "cusps": Artifact("the cusps of the best slice, proved by the exact pipeline",
                          _cols("""
            design: the best design's name
            rho1: its slice
            cusp: the cusp's label
            alpha_deg: alpha (degrees)
            theta1_deg: theta1 (degrees)
            rho2: rho2
            rho3: rho3
            multiplicity: 3
            rho2_ball: the ball of rho2
            rho3_ball: the ball of rho3""")),
        "verdict": Artifact("the study's verdict: the best design, its certified cusps, the "
                            "designs tried, the bound of the degrees"),
        "figure": Artifact("the best slice: its singular curve and certified cusps"),
    },
}


def artifact(stage: str, output: str) -> Artifact:
    """What output ``output`` of ``stage`` holds: its entry of :data:`ARTIFACTS`, a sidecar's
    (:data:`SIDECAR`), or a figure format's (``joint_pdf``: the entry ``joint``; ``png``: the
    entry ``figure``). A ``KeyError`` names an output nobody described.

    >>> artifact("roots", "table").columns[0][0], artifact("figures", "joint_svg").meaning[:9]
    ('root', 'the joint')
    """
    if output == "sidecar":
        return SIDECAR
    entries = ARTIFACTS.get(stage, {})
    stem, _, fmt = output.rpartition("_")
    if output in entries:
        return entries[output]
    if output in FIGURE_FORMATS and "figure" in entries:
        return entries["figure"]
    if fmt in FIGURE_FORMATS and stem in entries:
        return entries[stem]
    raise KeyError(f"output {output!r} of stage {stage!r} is not described in ARTIFACTS")

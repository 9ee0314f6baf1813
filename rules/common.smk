# Config validation and the small helpers the rules share.
#
# Snakemake has already parsed the config files, turning numbers into binary floats; the exact
# decimal text is recovered by reading the same files again, numbers kept as text, merged in
# Snakemake's order (workflow config, then --configfile files, then --config values), and
# checked by the one validator, rpr3alg.workflow.config.settings (the contract: CONTRACT there).
import json
import os
import sys
from pathlib import Path

from snakemake.settings.types import DeploymentMethod

BASEDIR = Path(workflow.basedir)
sys.path.insert(0, str(BASEDIR))
from rpr3alg.workflow.config import settings  # noqa: E402
from rpr3alg.workflow.folders import check_results_geometries, check_writable  # noqa: E402
from rpr3alg.workflow.loader import given_with_slices, load_config  # noqa: E402
from rpr3alg.core.errors import ConfigError, WriteError  # noqa: E402
from rpr3alg.core.exact import canonical_decimal  # noqa: E402
from rpr3alg.workflow import jobserver  # noqa: E402
from rpr3alg.workflow.hooks import run_ended, run_started  # noqa: E402
from rpr3alg.workflow.provenance import source_hash  # noqa: E402
from rpr3alg.workflow.stages import STAGES, log_path, output_path  # noqa: E402


def _config_files():
    """Config files in merge order: the workflow's own, then those given by --configfile."""
    cli = [Path(p).absolute() for p in workflow.config_settings.configfiles]
    own = [Path(p).absolute() for p in workflow.configfiles if Path(p).absolute() not in cli]
    if workflow.config_settings.replace_workflow_config:
        own = []
    return [p for p in own if p.exists()] + cli


ORIGINS = {}  # the config file that set each key last (load_config)
try:
    TEXT_CONFIG = load_config(_config_files(), dict(workflow.config_settings.config), ORIGINS)
    SETTINGS = settings(TEXT_CONFIG)
    check_results_geometries(SETTINGS)  # results/ of the working directory
    check_writable()  # .snakemake/ and results/ of the working directory
except ConfigError as exc:
    raise WorkflowError(f"invalid config: {exc}") from None
except WriteError as exc:
    raise WorkflowError(str(exc)) from None

GEOMETRY_NAMES = sorted(SETTINGS.geometries)

# The jobs run the package of this working tree (PYTHONPATH). Without --use-conda they run it
# with the Python that runs Snakemake (its virtual environment need not be activated); with
# --use-conda, with the Python of envs/rpr3alg.yaml, which holds the package's dependencies.
# Snakemake formats the prefix: braces are doubled twice.
USE_CONDA = DeploymentMethod.CONDA in workflow.deployment_settings.deployment_method
# With config job_server: true (the default), a local run's short slice jobs (not under
# --use-conda: their Python is the environment's) hand their stage to one warm process
# (rpr3alg/workflow/jobserver.py), started before the first job; its socket reaches the jobs in
# the environment, set once it listens.
JOB_SERVER = SETTINGS.job_server and not USE_CONDA
os.environ.pop(jobserver.ENV, None)  # never one this run did not start
shell.prefix(
    "set -euo pipefail; "
    + ("" if USE_CONDA else f"export PATH='{Path(sys.executable).parent}':\"$PATH\"; ")
    + f"export PYTHONPATH='{BASEDIR}'\"${{{{PYTHONPATH:+:$PYTHONPATH}}}}\"; "
)


# rpr3alg/workflow/hooks.py: the bytecode written once and the job server started before the
# first job; the server stopped and Snakemake's pending wake-ups cancelled after the last
onstart:
    run_started(BASEDIR, JOB_SERVER and workflow.local_exec)


onsuccess:
    run_ended()


onerror:
    run_ended()


wildcard_constraints:
    geometry="|".join(GEOMETRY_NAMES),
    # canonical_decimal's two forms: plain (14.98) and scientific (1e20, 1.7e-29)
    rho1=r"(0|[1-9][0-9]*)(\.[0-9]*[1-9])?|[1-9](\.[0-9]*[1-9])?e-?[1-9][0-9]*",
    batch=r"[0-9]+",
    cusp=r"[A-Z]+",


def raster_mem_mb(base, slices=1):
    """Memory (MB, the address space a job may take) of a stage that holds the mode rasters of
    ``slices`` slices: ``base`` plus 150 bytes a pixel (measured: modes at 2001 x 2001 peaks
    below 1000 MB, figures below 1500 MB)."""
    pixels = SETTINGS.modes_resolution ** 2 + SETTINGS.cspace_resolution ** 2
    return base + (150 * pixels * slices) // 10**6


def path(stage, output, **wildcards):
    """The path of ``output`` of ``stage`` (the registry's pattern), with ``wildcards`` filled."""
    return expand(output_path(stage, output), **{k: [v] for k, v in wildcards.items()})[0]


def wildcard(name):
    """A wildcard of the job as a parameter of its stage."""
    return lambda wc: wc[name]


def geometry_json(wildcards):
    """The geometry of a job as JSON of its exact decimal text."""
    return SETTINGS.geometry_json(wildcards.geometry)


def stage_hash(stage):
    """Hash of the code a stage runs (its module and what that imports): a change of it reruns
    the stage (and what follows)."""
    return source_hash(STAGES[stage].module)


# Every rule is made from its entry of the stage registry (rpr3alg/workflow/stages.py) by
# rules/stages.smk with the functions below; a wing's file of rules/ holds what the registry
# names and cannot hold itself (the functions of the wildcards that feed its parameters).

def source(stage, name):
    """Where the workflow takes parameter ``name`` of ``stage`` from (its ``Param.source``):
    the job's wildcard, its geometry, a config setting (read when the job is made: a study's
    settings exist only when the study is configured), or a function of the wing."""
    src = STAGES[stage].params[name].source
    if src == "wildcard":
        return wildcard(name)
    if src == "geometry":
        return geometry_json
    if src.startswith("settings."):
        attrs = src.split(".")[1:]

        def setting(wc):
            value = SETTINGS
            for a in attrs:
                value = getattr(value, a)
            return value
        return setting
    return globals()[src]


def stage_params(stage):
    """The parameters of ``stage``'s rule: each from its source, and the hash of its code."""
    out = {name: source(stage, name) for name in STAGES[stage].params}
    out["code"] = stage_hash(stage)
    return out


def expansion(stage, name):
    """The files of the list input ``name`` of ``stage`` (a function of the job's wildcards):
    one per batch of the stage that makes them, or per wildcards a wing function gives."""
    src, art, how = STAGES[stage].inputs[name]

    def files(wc):
        if how == "batches":
            count = source(src, "batches")(wc)
            each = [{"batch": i} for i in range(count)]
        else:
            each = globals()[how](wc)
        return [path(src, art, **{**dict(wc), **w}) for w in each]
    return files


def stage_inputs(stage):
    """The inputs of ``stage``, named as its run() keywords, paths from the stages that make
    them (a list of files for those the registry expands)."""
    out = {}
    for name, (src, art, *many) in STAGES[stage].inputs.items():
        out[name] = expansion(stage, name) if many else output_path(src, art)
    return out


def stage_outputs(stage):
    """The outputs of ``stage`` (patterns of the registry): those its rule shows in the HTML
    report marked so, those that are folders as directories."""
    r = STAGES[stage].rule
    out = {}
    for name, pattern in STAGES[stage].outputs.items():
        if name in r.directories:
            pattern = directory(pattern)
        elif name in r.reports:
            caption, category, sub = r.reports[name]
            pattern = report(pattern, caption=caption, category=category,
                             **({"subcategory": sub} if sub else {}))
        out[name] = pattern
    return out


def stage_resources(stage):
    """The memory (MB) and time (minutes) a job of ``stage`` may take (its rule in the
    registry: plus the mode rasters it holds, per slice of its list inputs)."""
    r = STAGES[stage].rule
    mem = r.mem_mb
    if r.memory == "raster":
        mem = raster_mem_mb(r.mem_mb)
    elif r.memory == "raster per slice":
        first = next(n for n, spec in STAGES[stage].inputs.items() if len(spec) == 3)
        mem = lambda wc: raster_mem_mb(r.mem_mb, len(expansion(stage, first)(wc)))
    return {"mem_mb": mem, "runtime": r.runtime}


def stage_shell(stage):
    """The command of a rule: the stage inside the memory and time the rule declares, every
    input, parameter and output of the registry passed by name, the log on standard error."""
    st = STAGES[stage]
    # -S: the command's first step, handing the stage to the job server, needs no site-packages
    # (their .pth files are 20 ms of every job's start); rpr3alg/__main__.py loads them itself
    # when it runs the stage (site.main(), what -S left out)
    words = ["python -S -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime}",
             stage]
    for name in st.inputs:
        words.append(f"--{name.replace('_', '-')} {{input.{name}}}")
    for name, par in st.params.items():
        value = f"{{params.{name}}}" if par.many else f"'{{params.{name}}}'"
        words.append(f"--{name.replace('_', '-')} {value}")
    for name in st.outputs:
        words.append(f"--{name.replace('_', '-')} {{output.{name}}}")
    return " ".join(words) + " 2> {log}"


def all_targets():
    """What the default target builds: cusps and figures of every slice of the config."""
    out = []
    for s in SETTINGS.slices:
        at = dict(geometry=s.geometry, rho1=s.rho1_text)
        out += [path("cusps", "cusps", **at), path("cusps", "rejected", **at),
                path("figures", "joint_png", **at), path("figures", "config_png", **at)]
    listed = {(s.geometry, s.rho1_text) for s in SETTINGS.slices}
    for tr in SETTINGS.trajectories:
        # only around slices the config lists, so a study runs exactly its slices
        if (tr.geometry, tr.rho1_text) in listed:
            out.append(path("trajectory", "table", geometry=tr.geometry, rho1=tr.rho1_text,
                            cusp=tr.cusp))
    # a connect entry needs only its slice's curve: every one of the study's own runs; those
    # inherited from the workflow's config, at the study's listed slices only
    own_connect = given_with_slices(ORIGINS, "connect")
    for geometry, rho1 in CONNECT:
        if own_connect or (geometry, rho1) in listed:
            out += [path("aspects", "table", geometry=geometry, rho1=rho1),
                    path("connect", "pairs", geometry=geometry, rho1=rho1)]
    for geometry in JOINT_LIMITS:
        out.append(path("joint_limits", "table", geometry=geometry))
    for design in DESIGN_MAPS:
        out.append(path("design_map", "table", design=design))
    for geometry in SETTINGS.panels:
        out.append(path("panel", "png", geometry=geometry))
    for s in SETTINGS.sweeps:
        out += [path(stage, output, geometry=s.geometry) for stage, output in
                (("sweep", "sweep"), ("sweep", "png"), ("critical", "table"),
                 ("completeness", "table"), ("surface", "ply"), ("explorer", "html"))]
    for c in SETTINGS.completeness:
        out.append(path("completeness", "table", geometry=c.geometry))
    if SETTINGS.conjecture:
        out.append(path("conjecture", "verdict"))
    if SETTINGS.max_cusps:
        out.append(path("max_cusps", "verdict"))
    if SETTINGS.record:
        out.append(path("record", "verdict"))
    return out

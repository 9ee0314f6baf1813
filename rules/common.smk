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
from rpr3alg.workflow.config import (  # noqa: E402
    check_results_geometries, check_writable, given_with_slices, load_config, settings)
from rpr3alg.core.errors import ConfigError, WriteError  # noqa: E402
from rpr3alg.core.exact import canonical_decimal  # noqa: E402
from rpr3alg.workflow import jobserver  # noqa: E402
from rpr3alg.workflow.hooks import run_ended, run_started  # noqa: E402
from rpr3alg.workflow.provenance import source_hash  # noqa: E402
from rpr3alg.workflow.stages import STAGES, is_many, output_path  # noqa: E402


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
    pixels = SETTINGS.modes_resolution ** 2 + SETTINGS.config_resolution ** 2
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


# Paths and commands of the rules come from the stage registry (rpr3alg/workflow/stages.py).

def stage_inputs(stage, **lists):
    """The inputs of ``stage``, named as its run() keywords, paths from the stages that make
    them; ``lists``: the inputs that are lists of files (functions of the wildcards)."""
    out = {}
    for name, (src, art, *many) in STAGES[stage].inputs.items():
        out[name] = lists[name] if many else output_path(src, art)
    return out


def stage_outputs(stage, reports=None, directories=()):
    """The outputs of ``stage`` (patterns of the registry); ``reports``: ``{name: kwargs of
    report()}`` for the outputs shown in the HTML report; ``directories``: outputs that are
    folders."""
    reports = reports or {}
    out = {}
    for name, path in STAGES[stage].outputs.items():
        if name in directories:
            path = directory(path)
        elif name in reports:
            path = report(path, **reports[name])
        out[name] = path
    return out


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


SWEEPS = {s.geometry: s for s in SETTINGS.sweeps}
# the range of the completeness proof of a geometry: its sweep's, or its completeness entry's
PROOF_RANGES = {**{s.geometry: s for s in SETTINGS.sweeps},
                **{c.geometry: c for c in SETTINGS.completeness}}


def sweep_range(wildcards):
    """A sweep's range as exact text ``from:to:step``."""
    s = SWEEPS[wildcards.geometry]
    return f"{s.start}:{s.stop}:{s.step}"


def surface_range(wildcards):
    """The surface's rho1 grid: the sweep's range in 100 steps (at least its own step)."""
    s = SWEEPS[wildcards.geometry]
    step = max(s.step, (s.stop - s.start) / 100)
    return f"{s.start}:{s.stop}:{step}"


def sweep_batches(stage, output):
    """The files of ``output`` of every batch of a geometry's sweep."""
    def files(wildcards):
        return [path(stage, output, geometry=wildcards.geometry, batch=i)
                for i in range(SETTINGS.sweep_batches)]
    return files


TRAJECTORIES = {(t.geometry, t.rho1_text, t.cusp): t for t in SETTINGS.trajectories}


def trajectory_setting(name):
    """A setting of the trajectory of a job, as text for the shell."""
    def get(wc):
        t = TRAJECTORIES[(wc.geometry, wc.rho1, wc.cusp)]
        if name == "contrast":
            return "true" if t.contrast else "false"
        return str(getattr(t, name))
    return get


CONNECT = {}     # (geometry, rho1 text) -> the slice's connect entries
for _c in SETTINGS.connect:
    CONNECT.setdefault((_c.geometry, _c.rho1_text), []).append(_c)


def connect_points(wc):
    """The connect entries of a slice as JSON text, for the shell."""
    return json.dumps([c.as_json() for c in CONNECT[(wc.geometry, wc.rho1)]], sort_keys=True)


def connect_limits(wc):
    """The distinct strokes of a slice's connect entries (JSON), for its aspects."""
    seen = []
    for c in CONNECT[(wc.geometry, wc.rho1)]:
        lim = c.as_json()["limits"]
        if lim is not None and lim not in seen:
            seen.append(lim)
    return json.dumps(seen)


def panel_inputs(stage, output):
    """The per-slice files a geometry's panel needs (``output`` of ``stage`` of each slice)."""
    def files(wildcards):
        return [path(stage, output, geometry=wildcards.geometry, rho1=canonical_decimal(r))
                for r in SETTINGS.panels[wildcards.geometry]]
    return files


def panel_rho1(wildcards):
    return " ".join(canonical_decimal(r) for r in SETTINGS.panels[wildcards.geometry])


# Studies over many geometries (rules/studies.smk)
STUDIES = "results/studies"   # their logs and benchmarks


def study_batches(stage, n):
    """The tables of the ``n`` batches of a study."""
    return [path(stage, "table", batch=i) for i in range(n)]


def included_geometries():
    """The named geometries of the maximum-cusp study, as a JSON list for the shell."""
    names = SETTINGS.max_cusps.include if SETTINGS.max_cusps else ()
    return json.dumps([json.loads(SETTINGS.geometry_json(n)) for n in names], sort_keys=True)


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
    return out

# rpr3alg: the cusp pipeline of Zein, Wenger and Chablat (Section 4.2, steps 1-7) and what
# follows from it (curves, modes, figures, aspects, the planner, sweeps, critical values, the
# studies, the design of joint limits). One rule per stage, each made from its entry of the stage registry
# (rpr3alg/workflow/stages.py: `python -m rpr3alg --help` lists them) by rules/stages.smk.
from snakemake.utils import min_version

min_version("9.27")  # as pyproject.toml


configfile: "config/config.yaml"


report: "report/workflow.rst"


include: "rules/common.smk"
include: "rules/maps.smk"
include: "rules/sweeps.smk"
include: "rules/studies.smk"
include: "rules/design.smk"
include: "rules/stages.smk"


# Trivial rules run on the submitting host under a cluster executor (profiles/slurm).
localrules:
    all,
    conjecture,


rule all:
    input:
        all_targets(),

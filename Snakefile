# rpr3alg: the cusp pipeline of Zein, Wenger and Chablat (Section 4.2, steps 1-7), one rule per
# stage: derive -> resultant -> factor -> roots -> backsub -> cusps; then, per slice, the
# singular curves, the assembly modes over the slice and the figures.
from snakemake.utils import min_version

min_version("9.27")  # as pyproject.toml


configfile: "config/config.yaml"


report: "report/workflow.rst"


include: "rules/common.smk"
include: "rules/derive.smk"
include: "rules/resultant.smk"
include: "rules/factor.smk"
include: "rules/roots.smk"
include: "rules/backsub.smk"
include: "rules/cusps.smk"
include: "rules/curves.smk"
include: "rules/modes.smk"
include: "rules/figures.smk"
include: "rules/sweep.smk"
include: "rules/trajectory.smk"
include: "rules/aspects.smk"
include: "rules/connect.smk"
include: "rules/explorer.smk"
include: "rules/panel.smk"
include: "rules/studies.smk"


# Trivial rules run on the submitting host under a cluster executor (profiles/slurm).
localrules:
    all,
    conjecture,


rule all:
    input:
        all_targets(),

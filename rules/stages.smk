# One rule per stage of the registry (rpr3alg/workflow/stages.py): its paths, parameters,
# message, log, benchmark and resources all come from the stage's entry (rules/common.smk),
# the parameters' sources from the functions of its wing (rules/maps.smk, sweeps.smk,
# studies.smk, design.smk). Adding a stage: its entry and its module; a rule file only for a new source.
#
# The loop's variable is named `rule` on purpose: Snakemake evaluates a rule's shell command
# again when the job runs, inside a function whose argument `rule` is the rule's name (the
# stage's), so the command is the stage's own there too (a test runs a rule of every wing).

for rule in STAGES:

    rule:
        name:
            rule
        message:
            STAGES[rule].rule.message
        input:
            **stage_inputs(rule),
        output:
            **stage_outputs(rule),
        params:
            **stage_params(rule),
        log:
            log_path(rule, "logs"),
        benchmark:
            log_path(rule, "benchmarks")
        conda:
            "../envs/rpr3alg.yaml"
        threads: 1
        resources:
            **stage_resources(rule),
        shell:
            stage_shell(rule)

del rule

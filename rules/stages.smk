# One rule per stage of the registry (rpr3alg/workflow/stages.py): its paths, parameters,
# message, log, benchmark and resources all come from the stage's entry (rules/common.smk),
# the parameters' sources from the functions of its wing (rules/maps.smk, sweeps.smk,
# studies.smk). Adding a stage: its entry and its module; a rule file only for a new source.

for _stage in STAGES:

    rule:
        name:
            _stage
        message:
            STAGES[_stage].rule.message
        input:
            **stage_inputs(_stage),
        output:
            **stage_outputs(_stage),
        params:
            **stage_params(_stage),
        log:
            log_path(_stage, "logs"),
        benchmark:
            log_path(_stage, "benchmarks")
        conda:
            "../envs/rpr3alg.yaml"
        threads: 1
        resources:
            **stage_resources(_stage),
        shell:
            stage_shell(_stage)

# Studies over many geometries (issue 8): the paper's conjecture on every factor of the
# resultant, and the maximum number of cusps over all slices. Batched: a few jobs per study.
# 
rule conjecture_batch:
    message:
        "conjecture: every factor of the resultant, batch {wildcards.batch}"
    input:
        **stage_inputs("conjecture_batch"),
    output:
        **stage_outputs("conjecture_batch"),
    params:
        seed=lambda wc: SETTINGS.conjecture.seed,
        geometries=lambda wc: SETTINGS.conjecture.geometries,
        slices=lambda wc: SETTINGS.conjecture.slices,
        batch=wildcard("batch"),
        batches=lambda wc: SETTINGS.conjecture.batches,
        digits=lambda wc: SETTINGS.conjecture.digits,
        code=stage_hash("conjecture_batch"),
    log:
        f"{STUDIES}/logs/conjecture_batch_{{batch}}.log",
    benchmark:
        f"{STUDIES}/benchmarks/conjecture_batch_{{batch}}.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=120,
    shell:
        stage_shell("conjecture_batch")


rule conjecture:
    message:
        "conjecture: merge the study and print its verdict"
    input:
        **stage_inputs("conjecture", batches=lambda wc: study_batches("conjecture_batch", SETTINGS.conjecture.batches)),
    output:
        **stage_outputs("conjecture", reports={"table": dict(caption="../report/conjecture.rst", category="Studies")}),
    params:
        seed=lambda wc: SETTINGS.conjecture.seed,
        code=stage_hash("conjecture"),
    log:
        f"{STUDIES}/logs/conjecture.log",
    benchmark:
        f"{STUDIES}/benchmarks/conjecture.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("conjecture")


rule max_cusps_batch:
    message:
        "max-cusps: every count interval of rho1 for the geometries of batch {wildcards.batch}"
    input:
        **stage_inputs("max_cusps_batch"),
    output:
        **stage_outputs("max_cusps_batch"),
    params:
        seed=lambda wc: SETTINGS.max_cusps.seed,
        geometries=lambda wc: SETTINGS.max_cusps.geometries,
        include=lambda wc: included_geometries(),
        rho1_range=lambda wc: f"{SETTINGS.max_cusps.start}:{SETTINGS.max_cusps.stop}",
        batch=wildcard("batch"),
        batches=lambda wc: SETTINGS.max_cusps.batches,
        digits=lambda wc: SETTINGS.max_cusps.digits,
        code=stage_hash("max_cusps_batch"),
    log:
        f"{STUDIES}/logs/max_cusps_batch_{{batch}}.log",
    benchmark:
        f"{STUDIES}/benchmarks/max_cusps_batch_{{batch}}.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=120,
    shell:
        stage_shell("max_cusps_batch")


rule max_cusps:
    message:
        "max-cusps: merge the study, prove and draw the slices of the maximum"
    input:
        **stage_inputs("max_cusps", batches=lambda wc: study_batches("max_cusps_batch", SETTINGS.max_cusps.batches)),
    output:
        **stage_outputs("max_cusps", reports={"table": dict(caption="../report/max_cusps.rst", category="Studies")}, directories=('figures',)),
    params:
        include=lambda wc: included_geometries(),
        digits=SETTINGS.precision_digits,
        code=stage_hash("max_cusps"),
    log:
        f"{STUDIES}/logs/max_cusps.log",
    benchmark:
        f"{STUDIES}/benchmarks/max_cusps.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        stage_shell("max_cusps")

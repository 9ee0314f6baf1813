rule factor:
    message:
        "factor: the factorisation (18) and Q, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("factor"),
    output:
        **stage_outputs("factor"),
    params:
        method=SETTINGS.method,
        code=stage_hash("factor"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/factor.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/factor.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("factor")

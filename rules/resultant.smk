rule resultant:
    message:
        "resultant: Res_a eliminating tan(alpha/2), {wildcards.geometry} rho1={wildcards.rho1} ({params.method} route)"
    input:
        **stage_inputs("resultant"),
    output:
        **stage_outputs("resultant"),
    params:
        rho1=wildcard("rho1"),
        method=SETTINGS.method,
        code=stage_hash("resultant"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/resultant.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/resultant.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("resultant")

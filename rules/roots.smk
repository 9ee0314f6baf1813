rule roots:
    message:
        "roots: certified real roots of Q at the exact h, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("roots"),
    output:
        **stage_outputs("roots"),
    params:
        geometry=geometry_json,
        digits=SETTINGS.precision_digits,
        method=SETTINGS.method,
        code=stage_hash("roots"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/roots.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/roots.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("roots")

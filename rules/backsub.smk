rule backsub:
    message:
        "backsub: alpha for each root of Q and the E1 test, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("backsub"),
    output:
        **stage_outputs("backsub"),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        digits=SETTINGS.precision_digits,
        method=SETTINGS.method,
        code=stage_hash("backsub"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/backsub.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/backsub.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("backsub")

rule curves:
    message:
        "curves: the whole singular curve F1 = 0, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("curves"),
    output:
        **stage_outputs("curves"),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        tolerance=SETTINGS.curve_tolerance or "auto",
        code=stage_hash("curves"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/curves.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/curves.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("curves")

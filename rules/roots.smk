rule roots:
    message:
        "roots: certified real roots of Q at the exact h, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        "results/{geometry}/rho1_{rho1}/Q.poly",
    output:
        table="results/{geometry}/rho1_{rho1}/roots.csv",
        sidecar="results/{geometry}/rho1_{rho1}/roots.json",
    params:
        geometry=geometry_json,
        digits=SETTINGS.precision_digits,
        method=SETTINGS.method,
        code=stage_hash("steps.roots"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} roots --Q {input} --geometry '{params.geometry}'"
        " --digits {params.digits} --method {params.method} --out {output.table} 2> {log}"

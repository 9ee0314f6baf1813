rule factor:
    message:
        "factor: the factorisation (18) and Q, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        "results/{geometry}/rho1_{rho1}/resultant.poly",
    output:
        table="results/{geometry}/rho1_{rho1}/factors.csv",
        Q="results/{geometry}/rho1_{rho1}/Q.poly",
        sidecar="results/{geometry}/rho1_{rho1}/factors.json",
    params:
        method=SETTINGS.method,
        code=stage_hash("steps.factor"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} factor --resultant {input} --out-table {output.table}"
        " --out-Q {output.Q} --method {params.method} 2> {log}"

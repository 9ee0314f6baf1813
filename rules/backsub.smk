rule backsub:
    message:
        "backsub: alpha for each root of Q and the E1 test, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        F1="results/{geometry}/derive/F1.poly",
        E1="results/{geometry}/derive/E1.poly",
        J="results/{geometry}/derive/J.poly",
        K="results/{geometry}/derive/K.poly",
        roots="results/{geometry}/rho1_{rho1}/roots.csv",
    output:
        table="results/{geometry}/rho1_{rho1}/couples.csv",
        sidecar="results/{geometry}/rho1_{rho1}/couples.json",
    params:
        geometry=geometry_json,
        digits=SETTINGS.precision_digits,
        method=SETTINGS.method,
        code=stage_hash("steps.backsub"),
        derive_dir=lambda wc: f"results/{wc.geometry}/derive",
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} backsub --derive-dir {params.derive_dir} --roots {input.roots}"
        " --geometry '{params.geometry}' --rho1 {wildcards.rho1} --digits {params.digits}"
        " --method {params.method} --out {output.table} 2> {log}"

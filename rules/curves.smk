rule curves:
    message:
        "curves: the whole singular curve F1 = 0, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        F1="results/{geometry}/derive/F1.poly",
    output:
        table="results/{geometry}/rho1_{rho1}/curves.csv",
        sidecar="results/{geometry}/rho1_{rho1}/curves.json",
    params:
        geometry=geometry_json,
        tolerance="auto" if SETTINGS.curve_tolerance is None else str(SETTINGS.curve_tolerance),
        code=stage_hash("maps.curves"),
        derive_dir=lambda wc: f"results/{wc.geometry}/derive",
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} curves --derive-dir {params.derive_dir} --geometry '{params.geometry}'"
        " --rho1 {wildcards.rho1} --tolerance {params.tolerance} --out {output.table} 2> {log}"

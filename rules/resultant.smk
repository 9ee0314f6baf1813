rule resultant:
    message:
        "resultant: Res_a eliminating tan(alpha/2), {wildcards.geometry} rho1={wildcards.rho1} ({params.method} route)"
    input:
        F1="results/{geometry}/derive/F1.poly",
        E1="results/{geometry}/derive/E1.poly",
        J="results/{geometry}/derive/J.poly",
        K="results/{geometry}/derive/K.poly",
    output:
        poly="results/{geometry}/rho1_{rho1}/resultant.poly",
        sidecar="results/{geometry}/rho1_{rho1}/resultant.json",
    params:
        method=SETTINGS.method,
        code=stage_hash("steps.resultant"),
        derive_dir=lambda wc: f"results/{wc.geometry}/derive",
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} resultant --derive-dir {params.derive_dir} --rho1 {wildcards.rho1}"
        " --method {params.method} --out {output.poly} 2> {log}"

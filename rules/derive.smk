rule derive:
    message:
        "derive: F1 (16), E1 (17), the kernel-route pair and the direct kinematics of {wildcards.geometry}"
    output:
        F1="results/{geometry}/derive/F1.poly",
        E1="results/{geometry}/derive/E1.poly",
        J="results/{geometry}/derive/J.poly",
        K="results/{geometry}/derive/K.poly",
        DK="results/{geometry}/derive/DK.poly",
        equations="results/{geometry}/derive/equations.txt",
        sidecar="results/{geometry}/derive/derive.json",
    params:
        geometry=geometry_json,
        code=stage_hash("steps.derive"),
        outdir=lambda wc: f"results/{wc.geometry}/derive",
    log:
        "results/{geometry}/logs/derive.log",
    benchmark:
        "results/{geometry}/benchmarks/derive.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} derive --geometry '{params.geometry}' --outdir {params.outdir} 2> {log}"

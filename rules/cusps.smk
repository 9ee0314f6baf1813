rule cusps:
    message:
        "cusps: triple-solution check (step 7), {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        couples="results/{geometry}/rho1_{rho1}/couples.csv",
        roots="results/{geometry}/rho1_{rho1}/roots.csv",
        dk="results/{geometry}/derive/DK.poly",
    output:
        cusps=report("results/{geometry}/rho1_{rho1}/cusps.csv", caption="../report/cusps.rst",
                     category="Slices", subcategory="{geometry} rho1={rho1}"),
        rejected="results/{geometry}/rho1_{rho1}/rejected.csv",
        sidecar="results/{geometry}/rho1_{rho1}/cusps.json",
    params:
        geometry=geometry_json,
        digits=SETTINGS.precision_digits,
        method=SETTINGS.method,
        code=stage_hash("steps.cusps"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/cusps.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/cusps.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} cusps --couples {input.couples} --roots {input.roots} --dk {input.dk}"
        " --geometry '{params.geometry}' --rho1 {wildcards.rho1} --digits {params.digits}"
        " --out {output.cusps} --out-rejected {output.rejected} --method {params.method}"
        " 2> {log}"

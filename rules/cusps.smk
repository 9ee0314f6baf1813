rule cusps:
    message:
        "cusps: triple-solution check (step 7), {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("cusps"),
    output:
        **stage_outputs("cusps", reports={"cusps": dict(caption="../report/cusps.rst", category="Slices", subcategory="{geometry} rho1={rho1}")}),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        digits=SETTINGS.precision_digits,
        method=SETTINGS.method,
        code=stage_hash("cusps"),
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
        stage_shell("cusps")


rule table:
    message:
        "table: the cusps of {wildcards.geometry} rho1={wildcards.rho1} as a LaTeX table"
    input:
        **stage_inputs("table"),
    output:
        **stage_outputs("table"),
    params:
        rho1=wildcard("rho1"),
        code=stage_hash("table"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/table.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/table.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("table")

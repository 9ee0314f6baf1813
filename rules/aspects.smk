rule aspects:
    message:
        "aspects: singularity-free regions of {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("aspects"),
    output:
        **stage_outputs("aspects", reports={"png": dict(caption="../report/aspects.rst", category="Aspects", subcategory="{geometry} rho1={rho1}")}),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        limits=connect_limits,
        code=stage_hash("aspects"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/aspects.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/aspects.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    shell:
        stage_shell("aspects")

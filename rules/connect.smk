rule connect:
    message:
        "connect: joining the assembly modes of {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("connect"),
    output:
        **stage_outputs("connect", reports={"png": dict(caption="../report/connect.rst", category="Aspects", subcategory="{geometry} rho1={rho1}")}, directories=("motions",)),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        points=connect_points,
        code=stage_hash("connect"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/connect.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/connect.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=30,
    shell:
        stage_shell("connect")

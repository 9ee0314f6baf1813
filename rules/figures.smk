rule figures:
    message:
        "figures: joint and configuration-space figures, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("figures"),
    output:
        **stage_outputs("figures", reports={"joint_png": dict(caption="../report/joint.rst", category="Slices", subcategory="{geometry} rho1={rho1}"), "config_png": dict(caption="../report/config.rst", category="Slices", subcategory="{geometry} rho1={rho1}")}),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        code=stage_hash("figures"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/figures.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/figures.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=raster_mem_mb(900),
        runtime=10,
    shell:
        stage_shell("figures")

rule trajectory:
    message:
        "trajectory: loop around cusp {wildcards.cusp}, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("trajectory"),
    output:
        **stage_outputs("trajectory", reports={"joint_png": dict(caption="../report/trajectory.rst", category="Trajectories", subcategory="{geometry} rho1={rho1} cusp {cusp}")}),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        cusp=wildcard("cusp"),
        radius=trajectory_setting("radius"),
        contrast=trajectory_setting("contrast"),
        code=stage_hash("trajectory"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/trajectory_{cusp}.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/trajectory_{cusp}.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("trajectory")

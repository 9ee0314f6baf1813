rule modes:
    message:
        "modes: assembly modes per region and raster, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        **stage_inputs("modes"),
    output:
        **stage_outputs("modes"),
    params:
        geometry=geometry_json,
        rho1=wildcard("rho1"),
        raster=SETTINGS.modes_json(),
        code=stage_hash("modes"),
    log:
        "results/{geometry}/logs/rho1_{rho1}/modes.log",
    benchmark:
        "results/{geometry}/benchmarks/rho1_{rho1}/modes.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=raster_mem_mb(500),
        runtime=10,
    shell:
        stage_shell("modes")

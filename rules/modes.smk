rule modes:
    message:
        "modes: assembly modes per region and raster, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        dk="results/{geometry}/derive/DK.poly",
        curves="results/{geometry}/rho1_{rho1}/curves.csv",
    output:
        modes="results/{geometry}/rho1_{rho1}/modes.csv",
        regions="results/{geometry}/rho1_{rho1}/regions.csv",
        config_regions="results/{geometry}/rho1_{rho1}/config_regions.csv",
        config_modes="results/{geometry}/rho1_{rho1}/config_modes.csv",
        sidecar="results/{geometry}/rho1_{rho1}/modes.json",
    params:
        geometry=geometry_json,
        raster=SETTINGS.modes_json(),
        code=stage_hash("maps.modes"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} modes --dk {input.dk} --curves {input.curves}"
        " --geometry '{params.geometry}' --rho1 {wildcards.rho1} --raster '{params.raster}'"
        " --out {output.modes} --out-regions {output.regions}"
        " --out-config {output.config_regions} --out-config-modes {output.config_modes} 2> {log}"

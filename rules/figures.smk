rule figures:
    message:
        "figures: joint and config views, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        modes="results/{geometry}/rho1_{rho1}/modes.csv",
        config_regions="results/{geometry}/rho1_{rho1}/config_regions.csv",
        config_modes="results/{geometry}/rho1_{rho1}/config_modes.csv",
        curves="results/{geometry}/rho1_{rho1}/curves.csv",
        cusps="results/{geometry}/rho1_{rho1}/cusps.csv",
        dk="results/{geometry}/derive/DK.poly",
    output:
        joint_png=report("results/{geometry}/rho1_{rho1}/joint.png", caption="../report/joint.rst",
                         category="Slices", subcategory="{geometry} rho1={rho1}"),
        joint_svg="results/{geometry}/rho1_{rho1}/joint.svg",
        config_png=report("results/{geometry}/rho1_{rho1}/config.png",
                          caption="../report/config.rst", category="Slices",
                          subcategory="{geometry} rho1={rho1}"),
        config_svg="results/{geometry}/rho1_{rho1}/config.svg",
        sidecar="results/{geometry}/rho1_{rho1}/figures.json",
    params:
        geometry=geometry_json,
        code=stage_hash("maps.figures"),
        outdir=lambda wc: f"results/{wc.geometry}/rho1_{wc.rho1}",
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} figures --geometry '{params.geometry}' --rho1 {wildcards.rho1}"
        " --modes {input.modes} --config-regions {input.config_regions}"
        " --config-modes {input.config_modes} --curves {input.curves} --cusps {input.cusps}"
        " --dk {input.dk} --outdir {params.outdir} 2> {log}"

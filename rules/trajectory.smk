rule trajectory:
    message:
        "trajectory: loop around cusp {wildcards.cusp}, {wildcards.geometry} rho1={wildcards.rho1}"
    input:
        curves="results/{geometry}/rho1_{rho1}/curves.csv",
        cusps="results/{geometry}/rho1_{rho1}/cusps.csv",
        dk="results/{geometry}/derive/DK.poly",
    output:
        table="results/{geometry}/rho1_{rho1}/trajectory_{cusp}.csv",
        summary="results/{geometry}/rho1_{rho1}/trajectory_{cusp}_summary.json",
        gif="results/{geometry}/rho1_{rho1}/trajectory_{cusp}.gif",
        joint=report("results/{geometry}/rho1_{rho1}/trajectory_{cusp}_joint.png",
                     caption="../report/trajectory.rst", category="Trajectories",
                     subcategory="{geometry} rho1={rho1} cusp {cusp}"),
        config="results/{geometry}/rho1_{rho1}/trajectory_{cusp}_config.png",
        manipulator="results/{geometry}/rho1_{rho1}/trajectory_{cusp}_manipulator.png",
        sidecar="results/{geometry}/rho1_{rho1}/trajectory_{cusp}.json",
    params:
        geometry=geometry_json,
        radius=trajectory_setting("radius"),
        contrast=trajectory_setting("contrast"),
        code=stage_hash("maps.trajectory"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} trajectory --geometry '{params.geometry}' --rho1 {wildcards.rho1}"
        " --cusp {wildcards.cusp} --radius {params.radius} {params.contrast}"
        " --curves {input.curves} --cusps {input.cusps} --dk {input.dk}"
        " --out {output.table} 2> {log}"

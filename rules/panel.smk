rule panel:
    message:
        "panel: small multiples of the slices of {wildcards.geometry} (the paper's Fig. 5)"
    input:
        modes=panel_inputs("modes"),
        curves=panel_inputs("curves"),
        cusps=panel_inputs("cusps"),
    output:
        png=report("results/{geometry}/panel.png", caption="../report/panel.rst",
                   category="Panels", subcategory="{geometry}"),
        svg="results/{geometry}/panel.svg",
        sidecar="results/{geometry}/panel.json",
    params:
        rho1=panel_rho1,
        code=stage_hash("maps.figures"),
    log:
        "results/{geometry}/logs/panel.log",
    benchmark:
        "results/{geometry}/benchmarks/panel.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=lambda wc: raster_mem_mb(900, len(SETTINGS.panels[wc.geometry])),
        runtime=10,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} panel --rho1 {params.rho1} --modes {input.modes}"
        " --curves {input.curves} --cusps {input.cusps}"
        " --title 'Singular curves and cusps of {wildcards.geometry} for increasing rho1'"
        " --stem results/{wildcards.geometry}/panel 2> {log}"

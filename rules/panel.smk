rule panel:
    message:
        "panel: small multiples of the slices of {wildcards.geometry} (the paper's Fig. 5)"
    input:
        **stage_inputs("panel", modes=panel_inputs("modes", "modes"), curves=panel_inputs("curves", "table"), cusps=panel_inputs("cusps", "cusps")),
    output:
        **stage_outputs("panel", reports={"png": dict(caption="../report/panel.rst", category="Panels", subcategory="{geometry}")}),
    params:
        rho1=panel_rho1,
        title=lambda wc: f"Singular curves and cusps of {wc.geometry} for increasing rho1",
        code=stage_hash("panel"),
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
        stage_shell("panel")

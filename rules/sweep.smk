rule sweep_Q:
    message:
        "sweep: Q(t, h, rho1) with rho1 symbolic, {wildcards.geometry}"
    input:
        **stage_inputs("sweep_Q"),
    output:
        **stage_outputs("sweep_Q"),
    params:
        geometry=geometry_json,
        code=stage_hash("sweep_Q"),
    log:
        "results/{geometry}/logs/sweep_Q.log",
    benchmark:
        "results/{geometry}/benchmarks/sweep_Q.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("sweep_Q")


rule sweep_batch:
    message:
        "sweep: certified slices, batch {wildcards.batch} of {wildcards.geometry}"
    input:
        **stage_inputs("sweep_batch"),
    output:
        **stage_outputs("sweep_batch"),
    params:
        geometry=geometry_json,
        rho1_range=sweep_range,
        batch=wildcard("batch"),
        batches=SETTINGS.sweep_batches,
        digits=lambda wc: SWEEPS[wc.geometry].digits,
        code=stage_hash("sweep_batch"),
    log:
        "results/{geometry}/logs/sweep_batch_{batch}.log",
    benchmark:
        "results/{geometry}/benchmarks/sweep_batch_{batch}.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    shell:
        stage_shell("sweep_batch")


rule critical:
    message:
        "critical: exact critical values of rho1 from the discriminant of Q, {wildcards.geometry}"
    input:
        **stage_inputs("critical"),
    output:
        **stage_outputs("critical", reports={"table": dict(caption="../report/critical.rst", category="Sweeps", subcategory="{geometry}")}),
    params:
        geometry=geometry_json,
        rho1_range=lambda wc: f"{SWEEPS[wc.geometry].start}:{SWEEPS[wc.geometry].stop}",
        digits=lambda wc: SWEEPS[wc.geometry].digits,
        code=stage_hash("critical"),
    log:
        "results/{geometry}/logs/critical.log",
    benchmark:
        "results/{geometry}/benchmarks/critical.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        stage_shell("critical")


rule completeness:
    message:
        "completeness: no cusp outside Q for every rho1 of the range, {wildcards.geometry}"
    input:
        **stage_inputs("completeness"),
    output:
        **stage_outputs("completeness"),
    params:
        geometry=geometry_json,
        rho1_range=lambda wc: f"{PROOF_RANGES[wc.geometry].start}:{PROOF_RANGES[wc.geometry].stop}",
        digits=lambda wc: PROOF_RANGES[wc.geometry].digits,
        code=stage_hash("completeness"),
    log:
        "results/{geometry}/logs/completeness.log",
    benchmark:
        "results/{geometry}/benchmarks/completeness.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        stage_shell("completeness")


rule sweep:
    message:
        "sweep: merge the batches of {wildcards.geometry}, draw the counts"
    input:
        **stage_inputs("sweep", batches=sweep_batches("sweep_batch", "table"), batch_cusps=sweep_batches("sweep_batch", "cusps")),
    output:
        **stage_outputs("sweep", reports={"png": dict(caption="../report/sweep.rst", category="Sweeps", subcategory="{geometry}")}),
    params:
        code=stage_hash("sweep"),
    log:
        "results/{geometry}/logs/sweep.log",
    benchmark:
        "results/{geometry}/benchmarks/sweep.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("sweep")


rule surface:
    message:
        "surface: the joint-space singularity surface of {wildcards.geometry} as a mesh (Fig. 6)"
    input:
        **stage_inputs("surface"),
    output:
        **stage_outputs("surface", reports={"png": dict(caption="../report/surface.rst", category="Sweeps", subcategory="{geometry}")}),
    params:
        geometry=geometry_json,
        rho1_range=surface_range,
        code=stage_hash("surface"),
    log:
        "results/{geometry}/logs/surface.log",
    benchmark:
        "results/{geometry}/benchmarks/surface.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        stage_shell("surface")

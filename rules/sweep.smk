rule sweep_Q:
    message:
        "sweep: Q(t, h, rho1) with rho1 symbolic, {wildcards.geometry}"
    input:
        J="results/{geometry}/derive/J.poly",
        K="results/{geometry}/derive/K.poly",
    output:
        Q="results/{geometry}/sweep/Q_symbolic.poly",
        cofactors="results/{geometry}/sweep/cofactors_symbolic.poly",
        sidecar="results/{geometry}/sweep/Q_symbolic.json",
    params:
        geometry=geometry_json,
        code=stage_hash("sweeps.sweep"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} sweep-Q --geometry '{params.geometry}' --out {output.Q}"
        " --out-cofactors {output.cofactors} 2> {log}"


rule sweep_batch:
    message:
        "sweep: certified slices, batch {wildcards.batch} of {wildcards.geometry}"
    input:
        Q="results/{geometry}/sweep/Q_symbolic.poly",
    output:
        batch="results/{geometry}/sweep/batch_{batch}.csv",
        cusps="results/{geometry}/sweep/cusps_{batch}.csv",
        sidecar="results/{geometry}/sweep/batch_{batch}.json",
    params:
        geometry=geometry_json,
        range=sweep_range,
        batches=SETTINGS.sweep_batches,
        digits=lambda wc: SWEEPS[wc.geometry].digits,
        code=stage_hash("sweeps.sweep"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} sweep-batch --geometry '{params.geometry}' --Q {input.Q}"
        " --range {params.range} --batch {wildcards.batch} --batches {params.batches}"
        " --digits {params.digits} --out {output.batch} --out-cusps {output.cusps} 2> {log}"


rule critical:
    message:
        "critical: exact critical values of rho1 from the discriminant of Q, {wildcards.geometry}"
    input:
        Q="results/{geometry}/sweep/Q_symbolic.poly",
        cofactors="results/{geometry}/sweep/cofactors_symbolic.poly",
    output:
        table=report("results/{geometry}/critical_rho1.csv", caption="../report/critical.rst",
                     category="Sweeps", subcategory="{geometry}"),
        sidecar="results/{geometry}/critical_rho1.json",
    params:
        geometry=geometry_json,
        range=lambda wc: f"{SWEEPS[wc.geometry].start}:{SWEEPS[wc.geometry].stop}",
        digits=lambda wc: SWEEPS[wc.geometry].digits,
        code=stage_hash("sweeps.critical"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} critical --geometry '{params.geometry}' --Q {input.Q}"
        " --cofactors {input.cofactors}"
        " --range {params.range} --digits {params.digits} --out {output.table} 2> {log}"


rule sweep:
    message:
        "sweep: merge the batches of {wildcards.geometry}, draw the counts"
    input:
        batches=sweep_batches("batch"),
        cusps=sweep_batches("cusps"),
        critical="results/{geometry}/critical_rho1.csv",
    output:
        sweep="results/{geometry}/sweep.csv",
        cusps="results/{geometry}/sweep_cusps.csv",
        png=report("results/{geometry}/sweep_counts.png", caption="../report/sweep.rst",
                   category="Sweeps", subcategory="{geometry}"),
        svg="results/{geometry}/sweep_counts.svg",
        sidecar="results/{geometry}/sweep.json",
    params:
        code=stage_hash("sweeps.sweep"),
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} sweep-merge --batches {input.batches} --cusps {input.cusps}"
        " --out {output.sweep} --out-cusps {output.cusps} --critical {input.critical} 2> {log}"


rule surface:
    message:
        "surface: the joint-space singularity surface of {wildcards.geometry} as a mesh (Fig. 6)"
    input:
        F1="results/{geometry}/derive/F1.poly",
        cusps="results/{geometry}/sweep_cusps.csv",
    output:
        ply="results/{geometry}/surface.ply",
        cusp_curve="results/{geometry}/cusp_curve.csv",
        png=report("results/{geometry}/surface.png", caption="../report/surface.rst",
                   category="Sweeps", subcategory="{geometry}"),
        sidecar="results/{geometry}/surface.json",
    params:
        geometry=geometry_json,
        range=surface_range,
        code=stage_hash("maps.surface"),
        derive_dir=lambda wc: f"results/{wc.geometry}/derive",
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
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} surface --derive-dir {params.derive_dir} --sweep-cusps {input.cusps}"
        " --geometry '{params.geometry}' --range {params.range} --out {output.ply} 2> {log}"

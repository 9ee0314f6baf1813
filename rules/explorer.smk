rule explorer:
    message:
        "explorer: the HTML page of the sweep of {wildcards.geometry}"
    input:
        **stage_inputs("explorer"),
    output:
        **stage_outputs("explorer"),
    params:
        geometry=geometry_json,
        code=stage_hash("explorer"),
    log:
        "results/{geometry}/logs/explorer.log",
    benchmark:
        "results/{geometry}/benchmarks/explorer.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    shell:
        stage_shell("explorer")

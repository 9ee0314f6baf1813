rule derive:
    message:
        "derive: F1 (16), E1 (17), the kernel-route pair and the direct kinematics of {wildcards.geometry}"
    input:
        **stage_inputs("derive"),
    output:
        **stage_outputs("derive"),
    params:
        geometry=geometry_json,
        code=stage_hash("derive"),
    log:
        "results/{geometry}/logs/derive.log",
    benchmark:
        "results/{geometry}/benchmarks/derive.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_shell("derive")

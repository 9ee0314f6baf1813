# Studies over many geometries (issue 8): the paper's conjecture on every factor of the
# resultant, and the maximum number of cusps over all slices. Batched: a few jobs per study.

rule conjecture_batch:
    message:
        "conjecture: every factor of the resultant, batch {wildcards.batch}"
    output:
        table=f"{STUDIES}/conjecture/batch_{{batch}}.csv",
        sidecar=f"{STUDIES}/conjecture/batch_{{batch}}.json",
    params:
        study=lambda wc: SETTINGS.conjecture,
        code=stage_hash("studies.conjecture"),
    log:
        f"{STUDIES}/logs/conjecture_batch_{{batch}}.log",
    benchmark:
        f"{STUDIES}/benchmarks/conjecture_batch_{{batch}}.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=120,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} conjecture-batch --seed {params.study.seed}"
        " --geometries {params.study.geometries} --slices {params.study.slices}"
        " --batch {wildcards.batch} --batches {params.study.batches}"
        " --digits {params.study.digits} --out {output.table} 2> {log}"


rule conjecture:
    message:
        "conjecture: merge the study and print its verdict"
    input:
        lambda wc: study_batches("conjecture", SETTINGS.conjecture.batches),
    output:
        table=report(f"{STUDIES}/conjecture/factors.csv", caption="../report/conjecture.rst",
                     category="Studies"),
        exceptions=f"{STUDIES}/conjecture/exceptions.csv",
        verdict=f"{STUDIES}/conjecture/verdict.txt",
        sidecar=f"{STUDIES}/conjecture/factors.json",
    params:
        seed=lambda wc: SETTINGS.conjecture.seed,
        code=stage_hash("studies.conjecture"),
    log:
        f"{STUDIES}/logs/conjecture.log",
    benchmark:
        f"{STUDIES}/benchmarks/conjecture.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} conjecture-merge --batches {input} --seed {params.seed}"
        " --out {output.table} --out-exceptions {output.exceptions}"
        " --out-verdict {output.verdict} 2> {log}"


rule max_cusps_batch:
    message:
        "max-cusps: every count interval of rho1 for the geometries of batch {wildcards.batch}"
    output:
        table=f"{STUDIES}/max_cusps/batch_{{batch}}.csv",
        sidecar=f"{STUDIES}/max_cusps/batch_{{batch}}.json",
    params:
        study=lambda wc: SETTINGS.max_cusps,
        include=lambda wc: included_geometries(),
        code=stage_hash("studies.max_cusps"),
    log:
        f"{STUDIES}/logs/max_cusps_batch_{{batch}}.log",
    benchmark:
        f"{STUDIES}/benchmarks/max_cusps_batch_{{batch}}.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=120,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} max-cusps-batch --seed {params.study.seed}"
        " --geometries {params.study.geometries} --include '{params.include}'"
        " --range {params.study.start}:{params.study.stop} --batch {wildcards.batch}"
        " --batches {params.study.batches} --digits {params.study.digits}"
        " --out {output.table} 2> {log}"


rule max_cusps:
    message:
        "max-cusps: merge the study, prove and draw the slices of the maximum"
    input:
        lambda wc: study_batches("max_cusps", SETTINGS.max_cusps.batches),
    output:
        table=report(f"{STUDIES}/max_cusps/max_cusps.csv", caption="../report/max_cusps.rst",
                     category="Studies"),
        cusps=f"{STUDIES}/max_cusps/proving_cusps.csv",
        verdict=f"{STUDIES}/max_cusps/verdict.txt",
        sidecar=f"{STUDIES}/max_cusps/max_cusps.json",
        figures=directory(f"{STUDIES}/max_cusps/figures"),
    params:
        include=lambda wc: included_geometries(),
        digits=SETTINGS.precision_digits,
        code=stage_hash("studies.max_cusps"),
    log:
        f"{STUDIES}/logs/max_cusps.log",
    benchmark:
        f"{STUDIES}/benchmarks/max_cusps.tsv"
    conda:
        "../envs/rpr3alg.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        "python -m rpr3alg --mem-mb {resources.mem_mb} --runtime {resources.runtime} max-cusps-merge --batches {input} --include '{params.include}'"
        " --digits {params.digits} --out {output.table} --out-cusps {output.cusps}"
        " --out-verdict {output.verdict} --figure-dir {output.figures} 2> {log}"

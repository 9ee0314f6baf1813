# Workflow profile, read by Snakemake automatically (profiles/default next to the Snakefile).
# A run killed in the middle leaves jobs marked incomplete; they are simply run again (every
# artifact is written to a temporary file and renamed, so none is ever partly written).
rerun-incomplete: true
# The greedy scheduler: the ILP one (Snakemake's default) runs a solver process at each
# scheduling step, 0.2-0.7 s of a run of 100 short jobs here (and 0.6 s of CPU); it optimises the
# deletion of temporary files, which this workflow does not have.
scheduler: greedy

# Workflow profile, read by Snakemake automatically (profiles/default next to the Snakefile).
# A run killed in the middle leaves jobs marked incomplete; they are simply run again (every
# artifact is written to a temporary file and renamed, so none is ever partly written).
rerun-incomplete: true

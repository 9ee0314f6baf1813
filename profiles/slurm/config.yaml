# SLURM profile: snakemake --profile profiles/slurm  (needs pip install -e ".[slurm]")
# Every job is submitted with sbatch by snakemake-executor-plugin-slurm; its threads, mem_mb and
# runtime (minutes) come from the rule. The rules `all` and `conjecture` (a merge of tables) run
# on the submitting host (localrules).
# The workflow profile profiles/default (rerun-incomplete) still applies.
#
# Account and partition belong to the user and the cluster, not to the workflow; give them on
# the command line, e.g.
#   snakemake --profile profiles/slurm --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# Without them the plugin guesses the account from sacct and takes the cluster's default
# partition. (They are not set here: --default-resources on the command line would replace a
# default-resources of this profile anyway.)
executor: slurm
# at most this many jobs queued or running at once
jobs: 50
# the shared file system may show a job's outputs on the submitting host a little late
latency-wait: 60
# a job that fails (e.g. a node lost) is tried once more; the artifacts are rewritten whole
retries: 1
printshellcmds: true

# Snakemake profile for running workflow/Snakefile on a Slurm cluster through
# snakemake-executor-plugin-slurm (pip install snakemake snakemake-executor-plugin-slurm):
#
#   snakemake -s workflow/Snakefile --workflow-profile workflow/profiles/slurm \
#       --config spec=my-sweep.toml out=/shared/out/my-sweep grainbox=/shared/bin/grainbox
#
# Set your account and partition below (or drop them where the cluster has defaults).
# Each member is one single-core job; `grainbox merge` runs at the end where snakemake
# runs (a local rule of the Snakefile).
executor: slurm
jobs: 100                 # members queued at once
latency-wait: 60          # s to wait for a member's files on a shared file system
rerun-incomplete: true    # a member killed by Slurm is redone (grainbox clears its leftovers)
retries: 1
printshellcmds: true
default-resources:
  slurm_account: "your-account"
  slurm_partition: "your-partition"
  runtime: 120            # minutes per member (more: --set-resources member:runtime=600)
  mem_mb: 2000
  cpus_per_task: 1

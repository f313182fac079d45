# SLURM profile: `snakemake --profile profiles/slurm` (docs/cluster.md).
# Jobs are submitted with sbatch by snakemake-executor-plugin-slurm; each job runs
# `srun ... snakemake --executor slurm-jobstep` on its node, so the working
# directory and the repository must be on a filesystem shared by all nodes.
#
# Run from the repository root, profiles/default/config.yaml is also loaded, as
# the *workflow* profile, and its values override the ones set here (see
# docs/cluster.md): keep cluster-specific settings that default/ also sets
# (cores, latency-wait, ...) on the command line.
executor: slurm
# At most this many jobs queued or running at once.
jobs: 100
# Jobs that are declared `localrules` (light aggregates, figures, report) run on
# the submitting host with these cores.
local-cores: 1

# Every job asks for these unless its rule or set-resources below says more.
# cpus_per_task follows the rule's `threads`; runtime in minutes; mem_mb in MB.
# Add `slurm_account: <account>` here if your cluster requires one.
default-resources:
  slurm_partition: debug
  runtime: 30
  mem_mb: 1000
  cpus_per_task: threads

# Per-rule requests where a cluster run should differ from the rule's own
# declaration. Measured with the benchmark: directive (BRAKEFIV_BENCHMARK=1,
# docs/performance-cluster.md): no job of the test config exceeds 374 MB or 8 s, so
# every declared request is enough; these rules ask for 2000 MB but peak below
# 260 MB (also in the default config), and a smaller request packs more jobs per node.
set-resources:
  paperb_pad: {mem_mb: 750}
  paperb_match: {mem_mb: 750}
  simulate_stop: {mem_mb: 750}

# The executor's own options.
# squeue works without slurmdbd (sacct does not) as long as slurmctld keeps
# finished jobs (MinJobAge, here 1 day); the executor falls back to sacct when
# MinJobAge is too short.
slurm-status-command: squeue
# Seconds before the first status check (and the reset value after a job ends).
slurm-init-seconds-before-status-checks: 10
# Keep the per-job SLURM logs (.snakemake/slurm_logs/rule_<rule>/<wildcards>/<jobid>.log).
slurm-keep-successful-logs: true
slurm-jobname-prefix: brakefiv

# Snakemake workflow profile: run gearstudy on a SLURM cluster.
#
#   pip install -e '.[slurm]'        # snakemake-executor-plugin-slurm >=2.8,<3
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/config.yaml
#
# Every rule except the light ones declared `localrules` in the Snakefile
# (all, tables, figures, report) is submitted with sbatch; snakemake itself
# stays on the submit host and polls the job states.
#
# Site-specific settings do not belong here; pass them on the command line:
#   --slurm-no-account              cluster without accounting / account
#   --slurm-status-command squeue   cluster without an accounting database
#                                   (needs MinJobAge >= 3 x the status interval)
#   --default-resources slurm_partition=NAME runtime=30 mem_mb=2000
#                                   (a CLI --default-resources replaces this
#                                   whole block, so repeat all three keys)
# tests/slurm/run_local_cluster.sh shows a complete invocation on a
# one-node cluster whose only partition is called "main".

executor: slurm
# Jobs queued or running in SLURM at any one time (not cores).
jobs: 50
# Wait this long for outputs to appear on a shared file system after a job ends.
latency-wait: 60
printshellcmds: true

# runtime in minutes, mem_mb in MB. cpus_per_task follows each rule's `threads:`.
default-resources:
  slurm_partition: main
  runtime: 30
  mem_mb: 2000

set-resources:
  # One job per grid of cases (backlash x damping): many steady-state solves.
  simulate_grid:
    runtime: 120
    mem_mb: 4000
  # Steady state plus Lyapunov exponent at each speed of the sweep.
  speed_sweep:
    runtime: 120
    mem_mb: 4000
  # Up and down continuation sweeps; sequential by nature, so long.
  bifurcation:
    runtime: 240
    mem_mb: 4000
  # One figure case: long time series, spectrum, Poincare section.
  figure_case:
    runtime: 30
    mem_mb: 2000

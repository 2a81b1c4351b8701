# Workflow profile for local runs. Snakemake 9 applies it by itself to a plain `snakemake --cores 2`
# run from the repository root: it looks for `profiles/default/` next to the Snakefile (the log
# says "Using workflow specific profile profiles/default"). `--workflow-profile none` disables it;
# `--workflow-profile workflow/profiles/slurm` replaces it on a cluster.
cores: 2
printshellcmds: false
show-failed-logs: true
# after a hard kill (SIGKILL, OOM, power loss): `snakemake --unlock && snakemake` reruns the
# jobs whose outputs are incomplete instead of stopping with IncompleteFilesException
rerun-incomplete: true
latency-wait: 5

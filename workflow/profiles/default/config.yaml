# Local runs: `snakemake --cores 2` picks this profile up automatically.
cores: 2
printshellcmds: false
show-failed-logs: true
rerun-incomplete: true
latency-wait: 5

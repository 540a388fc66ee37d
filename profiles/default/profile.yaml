# Workflow profile for local runs (Snakemake reads profiles/default/ automatically; override
# with --workflow-profile none). `snakemake reports` then uses both cores of a 2-core machine.
cores: 2
rerun-incomplete: true
show-failed-logs: true
printshellcmds: true

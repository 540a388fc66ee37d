# Workflow profile for local runs (Snakemake reads profiles/default/ automatically; override
# with --workflow-profile none). `snakemake reports` then uses both cores of a 2-core machine.
cores: 2
rerun-incomplete: true
show-failed-logs: true
# printshellcmds is off: every rule runs a Python script (script:), so Snakemake would print
# "Shell command: None" for each job; a job's command is in its log and its outputs' history.
printshellcmds: false
# The greedy scheduler: the default ILP one solves a CBC problem after every finished job, and with
# ~150 jobs of ~30 input files each that kept Snakemake's own process busy for about half the run,
# competing with the jobs for the two cores (docs/pipeline.md). Every job asks for one thread, so
# there is nothing for the ILP to optimise that greedy misses.
scheduler: greedy

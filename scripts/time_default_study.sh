#!/usr/bin/env bash
# The default study's wall time from an empty results folder (issue 12, item 3).
#
#   scripts/time_default_study.sh [REV] [-- SNAKEMAKE ARGS...]
#
# Clones this repository at REV (default: HEAD; committed files only) into a scratch directory,
# runs `snakemake -j2 reports` there with config/config.yaml (nothing from an earlier run: no
# results/, logs/, benchmarks/ or .snakemake/), with the clone's own sources first on PYTHONPATH
# and this repository's .venv/bin first on PATH (the environment installed, as the README says),
# then prints the wall time and the five slowest rules from the clone's benchmarks/**/*.tsv
# (Snakemake's `benchmark:` files; column `s` is each job's wall time). The scratch clone is
# kept and its path printed: compare its results with another run's by
#
#   .venv/bin/python scripts/compare_results.py OLD_CLONE NEW_CLONE
#
# Extra arguments after `--` go to snakemake (e.g. `-- --configfile config/ci.yaml`).
# On a shared machine the figures are upper bounds: the script prints the load average too.
#
# The compiled kernels (numba, cache=True) are cached next to the sources, in the clone's
# __pycache__: a fresh clone compiles them in its first jobs, each job that starts before the
# cache is written compiling them again. WARM=1 (the default) compiles them before the clock starts
# (as any earlier use of the installed environment would have) and prints how long that took;
# WARM=0 times the study with a cold cache.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
rev=HEAD
if [[ $# -gt 0 && $1 != "--" ]]; then
    rev=$1
    shift
fi
if [[ $# -gt 0 && $1 == "--" ]]; then
    shift
fi
venv_bin=${VENV_BIN:-"$repo/.venv/bin"}  # VENV_BIN: the environment's bin folder, if not this repository's .venv
[[ -x "$venv_bin/snakemake" ]] || { echo "no snakemake in $venv_bin: install the environment first (README)" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/calstudy-timing.XXXXXX")
git clone --quiet "$repo" "$work"
git -C "$work" checkout --quiet --detach "$rev"
echo "clone: $work at $(git -C "$work" rev-parse --short HEAD) ($rev)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"

cd "$work"
if [[ ${WARM:-1} != 0 ]]; then
    warm_start=$(date +%s.%N)
    PYTHONPATH="$work/src" "$venv_bin/python" - <<'PY'
# every faithful model once, scalar and batched: the nip forces, the linear stage, a two-step simulation
import numpy as np

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import MODELS, get_model
from calstudy.studies.simulation import modal_run, simulate

for name in MODELS:
    model = get_model(name)
    p = model.parameters()
    batch = model.parameters(kby=np.array([1.0, 1.1]) * float(p.kby))
    eigenanalysis(linearize(model, batch))
    eig = eigenanalysis(linearize(model, p))
    p2 = model.parameters(kby=1.1 * float(p.kby))
    runs = [modal_run(model, p, eig, 0, 1e-9, case="warm"), modal_run(model, p2, eig, 0, 1e-9, case="warm")]
    simulate(model, runs[:1], 2)  # one parameter point
    simulate(model, runs, 2)  # a batch over parameter points
PY
    printf 'compiled kernels warmed in %.1f s (WARM=0: time the study with a cold cache)\n' "$(echo "$(date +%s.%N) - $warm_start" | bc)"
fi
start=$(date +%s.%N)
status=0
PATH="$venv_bin:$PATH" PYTHONPATH="$work/src" snakemake -j2 reports "$@" >"$work/snakemake.out" 2>&1 || status=$?
end=$(date +%s.%N)
wall=$(echo "$end - $start" | bc)
if [[ $status -ne 0 ]]; then
    echo "snakemake failed (exit $status) after $wall s; see $work/snakemake.out" >&2
    tail -n 30 "$work/snakemake.out" >&2
    exit "$status"
fi
jobs=$(find benchmarks -name '*.tsv' | wc -l)
printf 'wall time: %.1f s for %d jobs with benchmarks (snakemake -j2 reports %s)\n' "$wall" "$jobs" "$*"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "sum of the jobs' wall times: $(find benchmarks -name '*.tsv' -exec sed -n 2p {} \; | awk '{s += $1} END {printf "%.1f s", s}')"
echo "five slowest rules (job wall time s, benchmark file):"
find benchmarks -name '*.tsv' | while read -r f; do
    printf '%s\t%s\n' "$(sed -n 2p "$f" | cut -f1)" "${f#benchmarks/}"
done | sort -rn | head -n 5 | awk -F'\t' '{printf "  %8.2f  %s\n", $1, $2}'

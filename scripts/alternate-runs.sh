#!/usr/bin/env bash
# Compares builds of the CLI by alternating them, so that the machine's slow spells fall on
# all of them alike (BENCHMARKS.md). Prints each build's median, lowest and lower quartile
# `run_time_s` of `hipwear simulate --json --quiet` with the given options.
#   scripts/alternate-runs.sh RUNS CPUS "BUILD..." [SIMULATE OPTIONS...]
# e.g. scripts/alternate-runs.sh 16 0,1 "/tmp/old/hipwear target/release/hipwear" \
#          --set wear_sample_interval=7e-4
# CPUS is a taskset list: 0 for one CPU, 0,1 for both.
set -euo pipefail
if [ $# -lt 3 ]; then
    sed -n '2,8p' "$0" >&2
    exit 2
fi
runs=$1 cpus=$2 builds=$3
shift 3
for b in $builds; do
    if [ ! -x "$b" ]; then
        echo "alternate-runs: the build \`$b\` is not an executable file" >&2
        exit 2
    fi
done
summary=$(mktemp)
trap 'rm -f "$summary"' EXIT
declare -A times
for _ in $(seq "$runs"); do
    for b in $builds; do
        # The summary is read after the run: a reader started beside it (a pipe into
        # Python) takes a core from a two-thread run for its own start-up.
        taskset -c "$cpus" "$b" simulate --json --quiet "$@" >"$summary"
        t=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["run_time_s"])' "$summary")
        times[$b]+=" $t"
    done
done
for b in $builds; do
    python3 - "$b" "${times[$b]}" <<'PY'
import statistics
import sys

t = [float(x) for x in sys.argv[2].split()]
q1 = statistics.quantiles(t, n=4, method="inclusive")[0] if len(t) > 1 else t[0]
print(f"{sys.argv[1]}: median {statistics.median(t):.4f} s, lowest {min(t):.4f} s, lower quartile {q1:.4f} s ({len(t)} runs)")
PY
done

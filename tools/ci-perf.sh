#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CI: runs `vorton-bench perf --quick` on the Release build and checks its CSV contract (issue 8): the
# header metric,value,unit,target and every named metric with a finite number. Speed is reported, never
# asserted (a shared CI machine's timings say nothing about a regression); the ratios are in the log.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out="$build/perf_quick.txt"
"./$build/bench/vorton-bench" perf --quick | tee "$out"
csv=$(grep -v '^#' "$out")
if [ "$(echo "$csv" | head -n 1)" != "metric,value,unit,target" ]; then
    echo "FAIL: vorton-bench perf: the first CSV line is not metric,value,unit,target"
    exit 1
fi
for m in direct_flops_fraction_of_peak tracer_bandwidth_fraction speedup_2_threads ms_step_reference_load \
         ms_step_reference_load_fire_bodies ms_step_solver_16k ms_step_solver_64k ms_step_scale_16k_500k \
         ms_step_scale_64k_1m bytes_per_vorton bytes_per_tracer; do
    value=$(echo "$csv" | awk -F, -v m="$m" '$1 == m { print $2 }')
    if ! awk -v v="$value" 'BEGIN { exit !(v != "" && v + 0 == v && v > 0 && v < 1e30) }'; then
        echo "FAIL: vorton-bench perf: metric $m has no finite positive value ('$value')"
        exit 1
    fi
done
echo "vorton-bench perf: all metrics present"

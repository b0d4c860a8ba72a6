#!/usr/bin/env bash
# Reproducible timing of the performance targets (docs/performance.md): runs the Google Benchmark
# suite twice in one go, on all cores and on one core (OMP_NUM_THREADS=1, the baseline), and prints
# each benchmark's time and the all-cores/one-core ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/release/bench/undulate_bench
[ -x "$bench" ] || { echo "timing: build the release preset first (scripts/setup)" >&2; exit 2; }
filter=${1:-.}
out=$(mktemp -d)
"$bench" --benchmark_filter="$filter" --benchmark_min_time=0.5 --benchmark_format=json >"$out/all.json"
OMP_NUM_THREADS=1 "$bench" --benchmark_filter="$filter" --benchmark_min_time=0.5 \
  --benchmark_format=json >"$out/one.json"
/usr/bin/python3 - "$out/all.json" "$out/one.json" <<'PY'
import json, sys
all_cores = {b["name"]: b for b in json.load(open(sys.argv[1]))["benchmarks"]}
one_core = {b["name"]: b for b in json.load(open(sys.argv[2]))["benchmarks"]}
print(f"{'benchmark':55s} {'all cores':>12s} {'one core':>12s} {'speed-up':>9s}")
for name, b in all_cores.items():
    o = one_core[name]
    unit = b["time_unit"]
    print(f"{name:55s} {b['real_time']:9.3f} {unit:2s} {o['real_time']:9.3f} {unit:2s} "
          f"{o['real_time'] / b['real_time']:8.2f}x")
PY
rm -rf "$out"

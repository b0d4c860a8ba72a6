#!/usr/bin/env bash
# Reproducible timing of the performance targets (docs/performance.md).
#
#   scripts/timing.sh [FILTER]   the Google Benchmark suite twice in one go, on all cores and on one
#                                core (OMP_NUM_THREADS=1, the baseline), with each benchmark's time
#                                and the all-cores/one-core ratio
#   scripts/timing.sh analyze [RUNS]
#                                `undulate analyze` on 10,000 frames x 21 points (scripts/
#                                bench_tracks.py), whole process, against numpy.loadtxt merely
#                                reading the same file (Debian's /usr/bin/python3), interleaved,
#                                medians of RUNS (5) each, and their ratios; analyze runs on all
#                                cores and on one (OMP_NUM_THREADS=1: faster on a loaded machine);
#                                BASELINE=path adds another build's analyze, interleaved with the
#                                rest (before/after in one run)
#   scripts/timing.sh field [RUNS]
#                                `undulate field PRESET --grid 101` for serpenoid-viscous,
#                                serpenoid-granular and lizard-kadwa, whole process, interleaved,
#                                medians of RUNS (5), against scripts/numpy_connection.py's time
#                                per point of the serpenoid-viscous connection (numpy, vectorised
#                                over the elements); BASELINE=path adds another build's runs
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = field ]; then
  exe=${UNDULATE:-build/release/undulate}
  [ -x "$exe" ] || { echo "timing: build the release preset first (scripts/setup)" >&2; exit 2; }
  [ -z "${BASELINE:-}" ] || [ -x "$BASELINE" ] || { echo "timing: no executable $BASELINE" >&2; exit 2; }
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
  /usr/bin/python3 - "$exe" "$out" "${2:-5}" "${BASELINE:-}" <<'PY'
import os, re, statistics, subprocess, sys, time
exe, out, runs, baseline = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
presets = ["serpenoid-viscous", "serpenoid-granular", "lizard-kadwa"]
builds = {"undulate": exe, **({"baseline": baseline} if baseline else {})}
times = {(b, p): [] for p in presets for b in builds}
numpy = []
# The first process after the numpy script runs slower (4–12 ms in medians here, whichever build):
# the short viscous runs come after the long ones, and the builds take turns at going first.
for run in range(runs):
    for preset in presets[1:] + presets[:1]:
        order = list(builds.items())
        for build, path in order if run % 2 == 0 else order[::-1]:
            start = time.perf_counter()
            subprocess.run([path, "-q", "field", preset, "--grid", "101", "--out", out + "/f"],
                           check=True, stdout=subprocess.DEVNULL)
            times[(build, preset)].append(time.perf_counter() - start)
    text = subprocess.run(["/usr/bin/python3", "scripts/numpy_connection.py", "101"], check=True,
                          capture_output=True, text=True).stdout
    numpy.append(float(re.search(r"([0-9.]+) us per point", text).group(1)) * 1e-6)
load = os.getloadavg()[0]
points = 101 * 101
print(f"undulate field PRESET --grid 101, whole process, median of {runs} (load average {load:.1f}):")
for (build, preset), t in times.items():
    median = statistics.median(t)
    print(f"  {build:9s} {preset:19s} {median * 1e3:8.1f} ms  {median / points * 1e6:6.2f} us/point"
          "   (runs: " + ", ".join(f"{x * 1e3:.0f}" for x in t) + ")")
per_point = statistics.median(numpy)
print(f"  numpy serpenoid-viscous connection: {per_point * 1e6:.1f} us per point")
for build in builds:
    median = statistics.median(times[(build, "serpenoid-viscous")])
    print(f"  ratio {build} serpenoid-viscous per point / numpy: {median / points / per_point:.4f}")
if baseline:
    for preset in presets:
        ratio = statistics.median(times[("undulate", preset)]) / statistics.median(times[("baseline", preset)])
        print(f"  ratio undulate / baseline, {preset}: {ratio:.3f}")
PY
  exit 0
fi
if [ "${1:-}" = analyze ]; then
  exe=${UNDULATE:-build/release/undulate}  # UNDULATE=path times another build
  [ -x "$exe" ] || { echo "timing: build the release preset first (scripts/setup)" >&2; exit 2; }
  runs=${2:-5}
  tracks=build/release/bench-tracks-10000x21.csv
  [ -f "$tracks" ] || /usr/bin/python3 scripts/bench_tracks.py "$tracks" 10000 21
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
  [ -z "${BASELINE:-}" ] || [ -x "$BASELINE" ] || { echo "timing: no executable $BASELINE" >&2; exit 2; }
  /usr/bin/python3 - "$exe" "$tracks" "$out" "$runs" "${BASELINE:-}" <<'PY'
import os, statistics, subprocess, sys, time
exe, tracks, out, runs, baseline = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
def analyze(path):
    return [path, "-q", "analyze", tracks, "--fps", "150", "--out", out + "/analyze"]
one_thread = {"OMP_NUM_THREADS": "1"}
commands = {  # name: (command, environment)
    "undulate analyze": (analyze(exe), {}),
    "  one thread": (analyze(exe), one_thread),
}
if baseline:
    commands["baseline analyze"] = (analyze(baseline), {})
    commands["  baseline, one thread"] = (analyze(baseline), one_thread)
commands["numpy.loadtxt"] = (["/usr/bin/python3", "-c",
                              "import sys, numpy; numpy.loadtxt(sys.argv[1], delimiter=',', skiprows=3)",
                              tracks], {})
times = {name: [] for name in commands}
for _ in range(runs):
    for name, (command, env) in commands.items():
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, **env))
        times[name].append(time.perf_counter() - start)
median = {name: statistics.median(t) for name, t in times.items()}
load = os.getloadavg()[0]
print(f"10,000 frames x 21 points, whole process, median of {runs} (load average {load:.1f}):")
if baseline:
    print(f"  baseline: {baseline}")
for name, t in times.items():
    print(f"  {name:23s} {median[name] * 1e3:8.1f} ms   (runs: "
          + ", ".join(f"{x * 1e3:.0f}" for x in t) + ")")
for name in commands:
    if name != "numpy.loadtxt":
        print(f"  ratio {name.strip()} / loadtxt: {median[name] / median['numpy.loadtxt']:.2f}")
PY
  exit 0
fi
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

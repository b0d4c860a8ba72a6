#!/usr/bin/env bash
# End-to-end checks of the undulate command line: help, exit codes, error messages, outputs and
# interrupted runs. Usage: cli_test.sh PATH/TO/undulate WORKDIR
set -u
undulate=$1
work=$2
# The real tracking files beside the repository (../shared/data/real), when present.
shared_data=$(cd "$(dirname "$0")/../../.." && pwd)/shared/data/real
tests=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
passed=0
failed=0

check() {  # check NAME EXPECTED_STATUS EXPECTED_STDERR_PATTERN -- command...
  local name=$1 status=$2 pattern=$3
  shift 4
  "$@" >out.txt 2>err.txt
  local got=$?
  if [ "$got" -ne "$status" ]; then
    echo "FAIL $name: exit $got, expected $status"; cat err.txt; failed=$((failed + 1)); return
  fi
  if [ -n "$pattern" ] && ! grep -qE -- "$pattern" err.txt out.txt; then
    echo "FAIL $name: output lacks /$pattern/"; cat err.txt; failed=$((failed + 1)); return
  fi
  passed=$((passed + 1))
}

expect_file() {  # expect_file NAME PATH PATTERN
  if [ -f "$2" ] && grep -qE -- "$3" "$2"; then passed=$((passed + 1)); else
    echo "FAIL $1: $2 missing or lacks /$3/"; failed=$((failed + 1)); fi
}

check help 0 "field.*height function" -- "$undulate" --help
for sub in analyze batch demo field gait optimize paper presets sweep; do check "help-$sub" 0 "Usage" -- "$undulate" $sub --help; done
check version 0 "undulate [0-9]+\.[0-9]+" -- "$undulate" --version
# HDF5 (and the libraries it depends on) is loaded only when an .h5 file is read.
if LD_DEBUG=files "$undulate" --version 2>&1 | grep -q "libhdf5"; then
  echo "FAIL lazy-hdf5: undulate --version loaded HDF5"; failed=$((failed + 1))
else passed=$((passed + 1)); fi
# The OpenMP team's placement (src/undulate/cli/thread_placement.hpp): its library initialised
# before libgomp, which reads the variables it sets.
inits=$(LD_DEBUG=files "$undulate" --version 2>&1 | sed -n 's/.*calling init: //p' |
        grep "libundulate_thread_placement\|libgomp" | xargs -n1 basename | tr '\n' ' ')
if [ "$inits" = "libundulate_thread_placement.so libgomp.so.1 " ]; then passed=$((passed + 1)); else
  echo "FAIL thread-placement: initialisation order '$inits'"; failed=$((failed + 1)); fi
# Its run paths and the MPI plugin's beside it: no empty entry, which the dynamic loader would read
# as the current folder (a library there loaded in place of libgomp, libm or libc).
for binary in "$undulate" "$(dirname "$undulate")/libundulate_mpi.so"; do
  [ -f "$binary" ] || continue
  if message=$(bash "$tests/check_run_paths.sh" "$binary"); then passed=$((passed + 1)); else
    echo "FAIL run-path: $message"; failed=$((failed + 1)); fi
done
# One C++ runtime: an executable that links its own (src/undulate/cli/CMakeLists.txt) loads no
# library at its start that needs libstdc++.so or libgcc_s, and exports none of the runtime's
# symbols (a library opened later, the MPI plugin, would bind to them); the thread placement
# library never needs libstdc++.so.
placement=$(ldd "$undulate" | awk '/libundulate_thread_placement/ {print $3}')
if objdump -p "$undulate" | grep -q 'NEEDED *libstdc++'; then
  own_runtime=false
else
  own_runtime=true
fi
if $own_runtime && ldd "$undulate" | grep -q 'libstdc++\|libgcc_s'; then
  echo "FAIL one-runtime: a library the executable loads needs libstdc++.so or libgcc_s"
  failed=$((failed + 1))
elif $own_runtime && nm -D --defined-only "$undulate" | grep -q '_Z\|__cxa\|_Unwind\|__gxx'; then
  echo "FAIL one-runtime: the executable exports its C++ runtime"; failed=$((failed + 1))
elif [ -n "$placement" ] && objdump -p "$placement" | grep -q 'NEEDED *libstdc++'; then
  echo "FAIL one-runtime: the thread placement library needs libstdc++.so"; failed=$((failed + 1))
else passed=$((passed + 1)); fi
sleap_h5=$shared_data/sleap_formats/predictions.analysis.h5
if [ -f "$sleap_h5" ]; then
  check sleap-h5 0 '"xi"' -- "$undulate" -q analyze "$sleap_h5" --fps 30 --out sleap-h5
  # Truncated copies read on several threads: HDF5's error stacks (per thread) stay silent.
  printf 'path,fps\n%s,30\n' "$sleap_h5" >h5_manifest.csv
  for i in 1 2 3 4 5 6; do
    head -c 4000 "$sleap_h5" >"truncated$i.h5"
    echo "truncated$i.h5,30" >>h5_manifest.csv
  done
  check h5-batch-threads 0 "truncated6.h5: cannot open as HDF5" -- env OMP_NUM_THREADS=4 "$undulate" -q batch h5_manifest.csv --out h5-batch
  if grep -q "HDF5-DIAG" err.txt; then
    echo "FAIL h5-batch-quiet: HDF5 printed its own error stack"; failed=$((failed + 1))
  else passed=$((passed + 1)); fi
fi
check no-subcommand 2 "subcommand" -- "$undulate"
check unknown-option 2 "" -- "$undulate" field purcell-viscous --bogus

printf '[body]\nkind = "chain"\nlinks = 3\n[substrate\nlaw = "viscous"\n' >malformed.toml
check malformed-toml 2 "malformed.toml:4: TOML syntax error" -- "$undulate" field malformed.toml
printf '[body]\nkind = "chain"\nlinks = 3\n[substrate]\nlaw = "viscous"\ndrag_ration = 2\n' >unknown.toml
check unknown-key 2 "unknown.toml:6: substrate.drag_ration: unknown key" -- "$undulate" field unknown.toml
check no-such-model 2 "no such model file or preset" -- "$undulate" field nothing-here
# The library names an override "override KEY=VALUE"; the CLI names its own by the flag.
check bad-k 2 "^undulate: error: --set substrate.drag_ratio=-1: substrate.drag_ratio: must be > 0, got -1" -- "$undulate" field purcell-viscous --set substrate.drag_ratio=-1
check one-point-grid 2 "field.points: must be >= 2" -- "$undulate" field purcell-viscous --set field.points=1
check one-point-grid-flag 2 "grid" -- "$undulate" field purcell-viscous --grid 1
check bad-set 2 "^undulate: error: --set nonsense: expected key.path=value" -- "$undulate" field purcell-viscous --set nonsense
check bad-gait 2 "--gait circle:r=-1: r: must be > 0" -- "$undulate" gait purcell-viscous --gait circle:r=-1
check non-convergent 1 "did not converge at shape r = \(" -- \
  "$undulate" -q field serpenoid-granular --grid 5 --set solver.max_iterations=1 --out nc
[ -e nc/field.csv ] && { echo "FAIL non-convergent left field.csv"; failed=$((failed + 1)); }

check field 0 "" -- "$undulate" -q field purcell-viscous --grid 11 --out f
expect_file field-csv f/field.csv "^r1,r2,A_x1,A_x2,A_y1,A_y2,A_theta1,A_theta2,H_x,H_y,H_theta"
expect_file field-units f/field.csv "^# units: r1\[rad\]"
expect_file field-json f/field.json "\"worst_relative_error\""
expect_file field-provenance f/field.json "\"command_line\": \".*field purcell-viscous --grid 11"
check gait 0 "\"exact\"" -- "$undulate" -q gait serpenoid-granular --gait ellipse:a=6,sigma=0.5,angle=45,direction=cw --steps 200 --out g
expect_file gait-json g/gait.json "\"speed_bl_per_cycle\""
expect_file gait-stokes g/gait.json "\"stokes\": \{"
expect_file gait-stokes-smooth g/gait.json "\"smooth\": true"
# A loop across the no-belly robot's contact-switch ridge: one warning line on stderr, flagged
# in gait.json; switching the law by --set drops the preset's granular coefficients.
check gait-stokes-warning 0 "^undulate gait: warning: the height function is not smooth" -- "$undulate" -q gait robot-nobelly --gait sinusoid:A=0.8,psi=90 --steps 100 --out gr
expect_file gait-stokes-flag gr/gait.json "\"smooth\": false"
check set-law-coefficient 2 "^undulate: error: --set substrate.c_f=0.3: substrate.c_f: is a coefficient of the granular law, not of coulomb \(to switch laws, an override substrate.law=coulomb drops" -- "$undulate" field serpenoid-granular --set substrate.law=coulomb --set substrate.c_f=0.3
check set-law 0 "\"exact\"" -- "$undulate" -q gait robot-belly --set substrate.law=coulomb --gait sinusoid:A=0.8,psi=90 --steps 100 --out gc
expect_file set-law-resolved gc/gait.json "\"mu_t\": 2"

# optimize: the optimum, its history and its loop; bad arguments (2); an optimiser or a solve that
# does not converge (1) says so and leaves the history.
check optimize 0 "\"exact_x\"" -- "$undulate" -q optimize serpenoid-granular --family ellipse --fix a=6 --starts 2 --grid 41 --steps 200 --out o
expect_file optimize-json o/optimize.json "\"success\": true"
expect_file optimize-history o/optimize.json "\"result\": \"converged: "
expect_file optimize-sigma o/optimize.json "\"sigma\": "
expect_file optimize-loop o/gait_loop.csv "^phi,r1,r2$"
check optimize-spec-roundtrip 0 "\"exact\"" -- "$undulate" -q gait serpenoid-granular --gait "$(sed -n 's/.*"spec": "\([^"]*\)".*/\1/p' o/optimize.json)" --steps 200 --out og
check optimize-bad-fix 2 "--fix psi=3: unknown key 'psi'" -- "$undulate" optimize serpenoid-granular --fix psi=3
check optimize-bad-family 2 "--family spline: expected ellipse or fourier:K" -- "$undulate" optimize serpenoid-granular --family spline
check optimize-bad-free 2 "^undulate: error: --free psi: unknown key 'psi'" -- "$undulate" optimize serpenoid-granular --free psi
check optimize-bad-amplitude 2 "^undulate: error: --amplitude 2:1: expected MIN:MAX" -- "$undulate" optimize serpenoid-granular --amplitude 2:1
check optimize-bad-objective 2 "--objective" -- "$undulate" optimize serpenoid-granular --objective best
check optimize-non-convergent-solve 1 "did not converge at shape r = \(" -- \
  "$undulate" -q optimize serpenoid-granular --grid 5 --set solver.max_iterations=1 --out onc
check optimize-evaluation-limit 1 "no start converged.*evaluation limit \(3\)" -- \
  "$undulate" -q optimize serpenoid-granular --grid 21 --starts 2 --max-evaluations 3 --out oel
expect_file optimize-failed-json oel/optimize.json "\"success\": false"
expect_file optimize-failed-status oel/optimize.json "^  \"status\": \"failed\",$"
expect_file optimize-failed-record oel/.undulate-failed "^optimize.json[[:space:]]"
expect_file optimize-manifest o/.undulate-output "^gait_loop.csv[[:space:]]"
# A failed optimize is a record, not a result set: optimize.json alone (no loop), under
# .undulate-failed, never the manifest; into the folder of a finished run it replaces that set.
cp -r o ofail
check optimize-failed-over-result 1 "no start converged.*\(history in ofail/optimize.json\)" -- \
  "$undulate" -q optimize serpenoid-granular --grid 21 --starts 2 --max-evaluations 3 --out ofail
for f in oel/gait_loop.csv oel/.undulate-output ofail/gait_loop.csv ofail/.undulate-output; do
  [ -e $f ] && { echo "FAIL optimize-failed left $f"; failed=$((failed + 1)); }
done
expect_file optimize-failed-over-result-json ofail/optimize.json "^  \"status\": \"failed\",$"

"$undulate" presets show serpenoid-coulomb >edited.toml
check preset-roundtrip 0 "" -- "$undulate" -q field edited.toml --grid 5 --set body.elements=16 --out p
expect_file preset-resolved p/field.json "\"elements\": 16"
check preset-unknown 2 "no such preset" -- "$undulate" presets show nope

# analyze: bad input exits 2 with a precise message; a synthetic trial from the demo analyses.
printf 'time,value\n1,2\n' >wrong_header.csv
check analyze-wrong-header 2 "wrong_header.csv:1: unrecognised header" -- "$undulate" analyze wrong_header.csv --fps 30
check demo 0 "synthetic-trial" -- "$undulate" -q demo --out demo
trial=demo/synthetic_trial_dlc.csv
printf '[body]\nmidline = ["p1", "nose", "p21"]\n' >unknown_part.toml
check analyze-unknown-part 2 "no body part 'nose'" -- "$undulate" analyze $trial --config unknown_part.toml --fps 150
printf '[body]\nmidline = ["p1"]\n' >one_point.toml
check analyze-one-point 2 "landmark s1 'p1' must come after s0" -- "$undulate" analyze $trial --config one_point.toml --fps 150
check analyze-zero-fps 2 "--fps 0: must be a finite frame rate > 0" -- "$undulate" analyze $trial --fps 0
check analyze-no-fps 2 "frame rate: not given or zero" -- "$undulate" analyze $trial
check analyze-all-dropped 2 "only 0 usable frames" -- "$undulate" analyze $trial --fps 150 --pcutoff 1
check analyze-bad-key 2 "analysis.curvatur: unknown key" -- "$undulate" analyze $trial --fps 150 --set analysis.curvatur=spline
check analyze-even-outlier-window 2 "--set tracks.outlier_window=4: tracks.outlier_window: must be 0 \(no rejection\) or odd" -- "$undulate" analyze $trial --fps 150 --set tracks.outlier_window=4
check analyze 0 "\"sigma\"" -- "$undulate" -q analyze $trial --fps 150 --out a
expect_file analyze-rejected a/summary.json "\"points_rejected\": 0"
expect_file analyze-summary a/summary.json "\"sigma_variance_ratio\""
expect_file analyze-shape a/shape.csv "^frame,time_s,w1,w2,usable"
expect_file analyze-curvature a/curvature.csv "^frame,time_s,kappa_s0.0000"

# sweeps over a gait field and over a model key
check sweep-gait 0 "\"sigma\":1" -- "$undulate" -q sweep serpenoid-granular --gait ellipse:a=6,direction=cw --vary sigma=0:1:3 --steps 100 --out sw
expect_file sweep-csv sw/sweep.csv "^sigma,exact_x,exact_y,exact_theta"
check sweep-model 0 "" -- "$undulate" -q sweep purcell-viscous --gait circle:r=0.5 --vary substrate.drag_ratio=1:3:3 --steps 100 --out sw2
check sweep-bad-vary 2 "--vary sigma=0:1:: expected KEY=START:STOP:COUNT" -- "$undulate" sweep serpenoid-granular --gait circle:r=1 --vary sigma=0:1:
check sweep-bad-value 2 "sigma: must be in \[0, 1\]" -- "$undulate" -q sweep serpenoid-granular --gait ellipse:a=6 --vary sigma=0:2:3 --out sw3

# limbs: contact and tip-over columns, tip-over share of a gait, schedules only where they apply
check field-limbs 0 "" -- "$undulate" -q field lizard-kadwa --grid 5 --set body.elements=16 --out fl
expect_file field-contact fl/field.csv "linearity_error,contact_FL,contact_FR,contact_HL,contact_HR,tipover,collision$"
expect_file field-limbs-json fl/field.json "\"contact_rule\": \"girdle-phase\""
check gait-limbs 0 "" -- "$undulate" -q gait lizard-long --set limbs.gamma=0.6 --gait circle:r=5,direction=cw --steps 100 --out gl
expect_file gait-tipover gl/gait.json "\"tipover_fraction\": 0\.[0-9]*[1-9]"
expect_file gait-loop-contact gl/gait_loop.csv "^phi,r1,r2,contact_FL,contact_FR,contact_HL,contact_HR,tipover$"
check gait-schedule 0 "" -- "$undulate" -q gait lizard-kadwa --set 'limbs.contact="schedule"' --set limbs.contact_width=0.02 --gait circle:r=5,direction=cw --steps 100 --out gs
expect_file gait-schedule-stokes gs/gait.json "\"stokes_unavailable\": \"the contact schedule"
check field-schedule 2 "contact schedule depends on the gait's phase" -- "$undulate" -q field lizard-kadwa --set 'limbs.contact="schedule"' --grid 5 --out fs
check limbs-bad-gamma 2 "limbs.gamma: must be >= 0 and <= 1, got 1.5" -- "$undulate" -q field lizard-kadwa --set limbs.gamma=1.5
check limbs-chain-girdle-phase 2 "limbs.contact: .*girdle-phase contact rule needs a serpenoid backbone" -- \
  "$undulate" -q field purcell-viscous --set 'limbs.contact="girdle-phase"'

# the robot presets: half-plane contact on a link chain, collision column, a sweep over psi
check field-robot 0 "" -- "$undulate" -q field robot-belly --grid 7 --out fr
expect_file field-robot-collision fr/field.csv "contact_HR,tipover,collision$"
check sweep-robot 0 "\"psi\"" -- "$undulate" -q sweep robot-nobelly --gait sinusoid:A=0.8,psi=0 --vary psi=0:180:4 --steps 60 --out srb

# a grid sweep; killed part-way and rerun, it computes the rest and gives the same bytes
sweep_args=(-q sweep lizard-kadwa --set body.elements=16 --gait circle:r=5,direction=cw --vary limbs.gamma=0:1:6 --vary limbs.length=0.05,0.3 --steps 60 --out sr)
check sweep-grid 0 "\"limbs.gamma\"" -- "$undulate" "${sweep_args[@]}"
expect_file sweep-grid-csv sr/sweep.csv "^limbs.gamma,limbs.length,exact_x,.*,tipover_fraction,status$"
mv sr/sweep.csv sweep_reference.csv && rm -rf sr
"$undulate" "${sweep_args[@]}" &
pid=$!
for _ in $(seq 1 600); do
  [ "$(wc -l <.sr.sweep-journal 2>/dev/null || echo 0)" -ge 3 ] && break
  sleep 0.05
done
kill -s INT $pid; wait $pid 2>/dev/null
rows_before=$(($(wc -l <.sr.sweep-journal) - 1))
check sweep-resumed 0 "" -- "$undulate" "${sweep_args[@]}"
if [ "$rows_before" -ge 2 ] && [ "$rows_before" -lt 12 ] && cmp -s sr/sweep.csv sweep_reference.csv && [ ! -e .sr.sweep-journal ]; then
  passed=$((passed + 1)); else echo "FAIL sweep-resume: $rows_before rows kept; $(diff sr/sweep.csv sweep_reference.csv | head -5)"; failed=$((failed + 1)); fi

# coordination and batch
printf '[body]\nmidline = [%s]\n[feet]\nfore_left = "FL"\nfore_right = "FR"\nhind_left = "HL"\nhind_right = "HR"\n' \
  "$(for i in $(seq 1 21); do printf '"p%d",' $i; done | sed 's/,$//')" >feet.toml
check analyze-feet 0 "" -- "$undulate" -q analyze $trial --fps 150 --config feet.toml --out af
expect_file analyze-coordination af/summary.json "\"hildebrand_class\": \"lateral-sequence diagonal couplets\""
expect_file analyze-strides af/strides.csv "^start_frame,end_frame,duration_s,length_bl"
expect_file analyze-phases af/phases.csv "^frame,time_s,phase_fore_girdle,phase_hind_girdle"
# the measured loop feeds the mechanics
check gait-from-analysis 0 "\"exact\"" -- "$undulate" -q gait serpenoid-viscous --gait file:a/shape.csv --steps 100 --out ga
check gait-file-missing 2 "^undulate: error: --gait file:nope/shape.csv: nope/shape.csv: cannot open" -- \
  "$undulate" -q gait serpenoid-viscous --gait file:nope/shape.csv --out gm
printf 'path,config,fps,species\n%s,feet.toml,150,A\n%s,,150,A\nwrong_header.csv,,150,B\n%s,,150,B\n' \
  "$trial" "$trial" "$trial" >manifest.csv
check batch 0 "" -- "$undulate" -q batch manifest.csv --out b --compare sigma:species
expect_file batch-trials b/trials.csv "unrecognised header"
expect_file batch-groups b/groups.csv "^column,group,metric,n,mean,sd"
expect_file batch-json b/batch.json "\"failed\": 1"
printf 'file,fps\nx.csv,1\n' >bad_manifest.csv
check batch-bad-manifest 2 "bad_manifest.csv:1: missing column 'path'" -- "$undulate" batch bad_manifest.csv --out bb
check batch-bad-compare 2 "no grouping column 'colour'" -- "$undulate" -q batch manifest.csv --out bc --compare sigma:colour
# Every trial has 300 frames: nothing to correlate, and the message names the pair.
check batch-constant-correlate 2 "^undulate: error: --correlate sigma:frames_total: a correlation needs values that vary" -- \
  "$undulate" -q batch manifest.csv --out bk --correlate sigma:frames_total

# Hostile input (issue #13): exit codes, bounds, the blamed source, output sets.
check_exit() {  # check_exit NAME EXPECTED_STATUS PATTERN FILE -- shell command (stderr to FILE)
  local name=$1 status=$2 pattern=$3 file=$4
  shift 5
  bash -c "$*"
  local got=$?
  if [ "$got" -ne "$status" ] || ! grep -qE -- "$pattern" "$file"; then
    echo "FAIL $name: exit $got (expected $status), $file:"; cat "$file"; failed=$((failed + 1)); return
  fi
  passed=$((passed + 1))
}
check_exit stdout-full 1 "writing to standard output failed" err.txt -- "'$undulate' presets show serpenoid-coulomb >/dev/full 2>err.txt"
check_exit stdout-closed 1 "writing to standard output failed" err.txt -- "'$undulate' presets show serpenoid-coulomb >&- 2>err.txt"
check batch-bad-set 2 "--set garbage: expected key.path=value" -- "$undulate" -q batch manifest.csv --out bs --set garbage
check batch-bad-set-key 2 "analysis.nope: unknown key" -- "$undulate" -q batch manifest.csv --out bs --set analysis.nope=1
[ -e bs ] && { echo "FAIL batch-bad-set wrote bs"; failed=$((failed + 1)); }
printf 'path,fps\nwrong_header.csv,150\nwrong_header.csv,150\n' >all_bad.csv
check batch-all-failed 1 "every trial of all_bad.csv failed \(2 of 2\)" -- "$undulate" -q batch all_bad.csv --out ab
expect_file batch-all-failed-table ab/trials.csv "unrecognised header"
check analyze-dev-zero 2 "/dev/zero: not a regular file" -- "$undulate" analyze /dev/zero --fps 30
check analyze-directory 2 "demo: is a directory" -- "$undulate" analyze demo --fps 30
printf '\xef\xbb\xbf' >bom.csv && cat $trial >>bom.csv
check analyze-bom 0 "" -- "$undulate" -q analyze bom.csv --fps 150 --out bom
printf '\xff\xfef\x00r\x00' >utf16.csv
check analyze-utf16 2 "utf16.csv: UTF-16 encoded text" -- "$undulate" analyze utf16.csv --fps 30
printf '[tracks]\nfps = -5\n' >bad_fps.toml
check fps-config-hidden 2 "bad_fps.toml:2: tracks.fps: must be >= 0" -- "$undulate" analyze $trial --config bad_fps.toml --fps 150
check fps-set-hidden 2 "--set tracks.fps=-1: tracks.fps" -- "$undulate" analyze $trial --set tracks.fps=-1 --fps 150
check fps-flag 2 "^undulate: error: --fps -3: must be a finite frame rate" -- "$undulate" analyze $trial --fps -3
check pcutoff-flag 2 "^undulate: error: --pcutoff 2: must be in \[0, 1\]" -- "$undulate" analyze $trial --fps 150 --pcutoff 2
check xi-max-unbounded 2 "analysis.xi_max: must be > 0 and <= 20, got 1e\+09" -- "$undulate" analyze $trial --fps 150 --set analysis.xi_max=1e9
check field-points-bound 2 "field.points: must be >= 2 and <= 2001" -- "$undulate" field purcell-viscous --set field.points=100000
check elements-bound 2 "^undulate: error: --set body.elements=100000: body.elements: must be >= 2 and <= 4096, got 100000" -- "$undulate" gait serpenoid-viscous --set body.elements=100000 --gait circle:r=1 --out eb
check set-modes-conflict 2 "^undulate: error: --set body.modes=2: body.modes: conflicts with the model's body.spatial_frequency \(preset serpenoid-viscous:9\): a backbone's curvature basis is body.modes or body.spatial_frequency, not both" -- "$undulate" field serpenoid-viscous --set body.modes=2 --grid 11 --out mc
check gait-centre-unbounded 2 "^undulate: error: --gait ellipse:a=1,cx=1e308: cx: must be within \[-1e6, 1e6\] \(the widest field window\), got 1e\+308$" -- "$undulate" gait serpenoid-viscous --gait "ellipse:a=1,cx=1e308" --out gu
# Optimize options no loop in the window can satisfy: refused before any field, naming the flag,
# the value and the window, in short numbers (they had run, then failed with 300 digits).
check optimize-centre-outside 2 "^undulate: error: --fix cx=1e308: cx = 1e\+308 is outside the search window's r1 range \[-8, 8\]; the window is the model's field.r1, field.r2$" -- "$undulate" optimize serpenoid-viscous --fix cx=1e308 --grid 21 --starts 1 --out oco
check optimize-amplitude-outside 2 "^undulate: error: --amplitude 100:200: the smallest amplitude a = 100 exceeds 11.359, the largest semi-major axis of an ellipse inside the search window r1 \[-8, 8\], r2 \[-8, 8\] \(centre cx = 0, cy = 0\); the window is the model's field.r1, field.r2$" -- "$undulate" optimize lizard-kadwa --amplitude 100:200 --out oao
check optimize-no-room-for-default-amplitude 2 "^undulate: error: --fix cx=7.99 --fix sigma=1: the smallest amplitude a = 0.4 exceeds 0.042," -- "$undulate" optimize serpenoid-viscous --fix cx=7.99 --fix sigma=1 --out oao
for f in eb mc gu oco oao; do [ -e $f ] && { echo "FAIL refused run wrote $f"; failed=$((failed + 1)); }; done
check midline-blames-key 2 "unknown_part.toml:2: body.midline: no body part 'nose' in" -- "$undulate" analyze $trial --config unknown_part.toml --fps 150
printf '[feet]\nfore_left = "paw"\n' >bad_foot.toml
check feet-blames-key 2 "bad_foot.toml:2: feet.fore_left: no body part 'paw'" -- "$undulate" analyze $trial --config bad_foot.toml --fps 150
{ for r in $(seq 1 40); do echo "$(python3 -c "import math; print(','.join(str(math.sin(6.28*($r/10.0+0.7*k/20))) for k in range(21)))")"; done
  printf '1e308%.0s' ; for k in $(seq 1 20); do printf ',1e308'; done; echo; } >overflow_kappa.csv
check kappa-overflow 1 "computation failed: overflow_kappa.csv: .* is (nan|inf)" -- "$undulate" -q analyze overflow_kappa.csv --fps 30 --out ko
[ -e ko ] && { echo "FAIL kappa-overflow wrote ko"; failed=$((failed + 1)); }
# An analysis with feet, then one without, into one folder: the second set replaces the first.
"$undulate" -q analyze $trial --fps 150 --config feet.toml --out set >/dev/null
check analyze-replaces-set 0 "" -- "$undulate" -q analyze $trial --fps 150 --out set
[ -e set/strides.csv ] && { echo "FAIL analyze-replaces-set kept strides.csv"; failed=$((failed + 1)); }
expect_file analyze-set-manifest set/.undulate-output "^summary.json[[:space:]][0-9a-f]{16}$"
[ -z "$(ls -A . | grep -E '^\.(set|a|b|demo)\.(staging|lock)')" ] || { echo "FAIL staging left: $(ls -A | grep staging)"; failed=$((failed + 1)); }
# A second writer to a locked folder is refused, naming the folder.
flock .locked.lock sleep 3 &
sleep 0.5
check second-writer 2 "locked: another undulate run .* is writing to this folder" -- "$undulate" -q analyze $trial --fps 150 --out locked
wait
# A failing figure script: one accurate line, no traceback; the data are still committed.
mkdir -p fakepy/matplotlib && printf 'raise RuntimeError("broken backend")\n' >fakepy/matplotlib/__init__.py
check_exit figures-fail 1 "figures: plot_analysis.py failed \(exit status 1\): .*RuntimeError: broken backend" err.txt -- "PYTHONPATH=fakepy '$undulate' -q analyze $trial --fps 150 --out fig --figures 2>err.txt >/dev/null"
if grep -q Traceback err.txt || [ "$(grep -vc '^undulate: warning' err.txt)" -ne 1 ]; then echo "FAIL figures-fail: not one line"; cat err.txt; failed=$((failed + 1)); else passed=$((passed + 1)); fi
expect_file figures-fail-data fig/summary.json "\"quality\""

# Deterministic output for the same input.
"$undulate" -q field serpenoid-coulomb --grid 7 --out d1 && "$undulate" -q field serpenoid-coulomb --grid 7 --out d2
if cmp -s <(grep -v '^#' d1/field.csv) <(grep -v '^#' d2/field.csv); then passed=$((passed + 1)); else echo "FAIL deterministic"; failed=$((failed + 1)); fi

# analyze writes the same bytes on any number of threads (its frames are shared among them).
for threads in 1 2 3; do OMP_NUM_THREADS=$threads "$undulate" -q analyze $trial --fps 150 --out t$threads; done
for threads in 2 3; do
  for f in summary.json shape.csv curvature.csv curvature_reconstructed.csv; do
    if cmp -s <(grep -v '^#\|"command_line"' t1/$f) <(grep -v '^#\|"command_line"' t$threads/$f); then
      passed=$((passed + 1)); else echo "FAIL analyze-threads: t1/$f and t$threads/$f differ"; failed=$((failed + 1)); fi
  done
done

# The force balance's vector copies (UNDULATE_VECTOR_ISA): an unknown name is refused before any
# work, a copy the processor lacks likewise, and each copy's field agrees with the baseline's to
# rounding.
check vector-isa-unknown 2 '^undulate: error: UNDULATE_VECTOR_ISA="sse9": expected baseline, avx2 or avx512' -- \
  env UNDULATE_VECTOR_ISA=sse9 "$undulate" -q field serpenoid-granular --grid 5 --out isa-bad
if [ ! -e isa-bad ]; then passed=$((passed + 1)); else echo "FAIL vector-isa-unknown wrote isa-bad"; failed=$((failed + 1)); fi
UNDULATE_VECTOR_ISA=baseline "$undulate" -q field serpenoid-granular --grid 11 --out isa-baseline
for isa in avx2 avx512 widest; do
  if [ $isa = widest ]; then
    env -u UNDULATE_VECTOR_ISA "$undulate" -q field serpenoid-granular --grid 11 --out isa-$isa 2>err.txt
  else
    UNDULATE_VECTOR_ISA=$isa "$undulate" -q field serpenoid-granular --grid 11 --out isa-$isa 2>err.txt
  fi
  status=$?
  if [ $status -eq 2 ] && grep -q "^undulate: error: UNDULATE_VECTOR_ISA=\"$isa\": this processor does not support it" err.txt; then
    passed=$((passed + 1)); continue  # refused, as it must be where the processor lacks it
  fi
  if [ $status -eq 0 ] && /usr/bin/python3 - isa-baseline/field.csv isa-$isa/field.csv <<'PY'
import csv, sys
def rows(path):
    with open(path) as f:
        return [[float(x) for x in r] for r in csv.reader(l for l in f if l[0] not in "#r")]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == len(b) == 121, (len(a), len(b))
for j in range(len(a[0])):
    scale = max(abs(r[j]) for r in a) or 1.0
    worst = max(abs(x[j] - y[j]) for x, y in zip(a, b)) / scale
    assert worst <= 1e-12, (j, worst)
PY
  then passed=$((passed + 1)); else echo "FAIL vector-isa-$isa: exit $status, or its field differs from the baseline's"; cat err.txt; failed=$((failed + 1)); fi
done

# A run killed before it finishes leaves no result file and no temporary.
for signal in TERM KILL; do
  rm -rf killed && mkdir killed
  "$undulate" -q field serpenoid-granular --grid 301 --out killed &
  pid=$!
  sleep 1
  kill -s $signal $pid
  wait $pid 2>/dev/null
  if [ -z "$(ls -A killed)" ]; then passed=$((passed + 1)); else
    echo "FAIL killed-$signal left: $(ls -A killed)"; failed=$((failed + 1)); fi
done

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]

#!/usr/bin/env bash
# `undulate paper --quick`: every file, parsed, every cited number equal to its data file's
# (paper_check.py); a bad --out exits 2 without output; with MODE=full also an interrupted and
# resumed run that ends with the same files as an uninterrupted one. MODE=arguments checks only the
# bad --out cases (the sanitizer build: the stages' code is covered there by the other tests).
# Usage: paper_test.sh PATH/TO/undulate WORKDIR [arguments|full]
set -u
undulate=$1
work=$2
mode=${3:-full}
check_script="$(cd "$(dirname "$0")" && pwd)/paper_check.py"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
passed=0
failed=0
result() {  # result NAME CONDITION_STATUS [DETAIL]
  if [ "$2" -eq 0 ]; then passed=$((passed + 1)); else echo "FAIL $1 ${3:-}"; failed=$((failed + 1)); fi
}

touch a_file
"$undulate" -q paper --quick --out a_file 2>err.txt
result bad-out-regular-file $([ $? -eq 2 ] && grep -q "a_file" err.txt && [ ! -e .a_file.paper-journal ]; echo $?) "$(cat err.txt)"
"$undulate" -q paper --quick --out a_file/below 2>err.txt
result bad-out-below-a-file $([ $? -eq 2 ] && [ -f a_file ]; echo $?) "$(cat err.txt)"

if [ "$mode" = arguments ]; then
  echo "paper: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
  exit
fi

"$undulate" -q paper --quick --out paper >out.txt 2>err.txt
result paper-quick $? "$(tail -3 err.txt)"
/usr/bin/python3 "$check_script" paper >check.txt 2>&1
result paper-check $? "$(cat check.txt)"
result paper-no-journal $([ ! -e .paper.paper-journal ]; echo $?)

if [ "$mode" = full ]; then
  mv paper reference
  "$undulate" -q paper --quick --out paper &
  pid=$!
  for _ in $(seq 1 1200); do  # until the journal holds the kinematics and part of Fig. 4c
    [ -d .paper.paper-journal/fig4c/field-lizard-fore-only ] && break
    sleep 0.05
  done
  kill -s INT $pid; wait $pid 2>/dev/null
  result paper-interrupted $([ ! -e paper ] && [ -d .paper.paper-journal/kinematics ]; echo $?)
  # A finished command's file edited in the journal: that command runs again (else the edited
  # file would reach the results and differ from the reference below).
  edited=$(find .paper.paper-journal/kinematics -name '*.csv' | sort | head -1)
  [ -n "$edited" ] && printf 'edited\n' >>"$edited"
  result paper-journal-edited $([ -n "$edited" ]; echo $?) "no CSV in the journal's kinematics"
  "$undulate" -q paper --quick --out paper 2>err.txt >/dev/null
  result paper-resumed $? "$(tail -3 err.txt)"
  diff -r -q reference paper >diff.txt 2>&1
  result paper-resumed-identical $? "$(head -5 diff.txt)"
fi
echo "paper: $passed passed, $failed failed"
[ "$failed" -eq 0 ]

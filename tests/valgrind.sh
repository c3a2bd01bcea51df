#!/bin/sh
# Runs each test program given under valgrind memcheck (any error or
# definite/indirect leak fails it), sums their RESULT lines like
# tests/run.sh, and ends with "N passed, N failed". PCT_QUICK=1 trims the
# heaviest repetitions of the reliability tests (see tests/pct_synth.h).
VG=${VALGRIND:-valgrind}
passed=0; failed=0
command -v "$VG" >/dev/null 2>&1 || { echo "valgrind not found (apt-get install valgrind)"; echo "0 passed, 1 failed"; exit 1; }
for t in "$@"; do
  echo "== valgrind $t"
  out=$(PCT_QUICK=1 PCT_CALL_BOUND_S=300 "$VG" -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
        --show-leak-kinds=definite,indirect "$t" 2>&1); rc=$?
  printf '%s\n' "$out" | grep -v '^RESULT '
  res=$(printf '%s\n' "$out" | grep '^RESULT ' | tail -1)
  if [ -z "$res" ]; then
    echo "FAIL $t exited with status $rc before reporting"; failed=$((failed + 1))
  else
    p=$(echo "$res" | cut -d' ' -f2); f=$(echo "$res" | cut -d' ' -f3)
    passed=$((passed + p)); failed=$((failed + f))
    if [ "$rc" -eq 99 ]; then echo "FAIL $t: valgrind reported errors"; failed=$((failed + 1)); fi
  fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

#!/bin/sh
# Runs each test program given under valgrind memcheck (any error or
# definite/indirect leak fails it), sums their RESULT lines like
# tests/run.sh, and ends with "N passed, N failed". PCT_QUICK=1 trims the
# heaviest repetitions of the reliability tests (see tests/pct_synth.h).
# PCT_JOBS=N runs N programs at a time (default 1; make valgrind: 2); the
# output keeps the order given (tests/pool.sh).
VG=${VALGRIND:-valgrind}
command -v "$VG" >/dev/null 2>&1 || { echo "valgrind not found (apt-get install valgrind)"; echo "0 passed, 1 failed"; exit 1; }
. "$(dirname "$0")/pool.sh"
run_one() {
  t=$1; p=0; f=0
  echo "== valgrind $t"
  out=$(PCT_QUICK=1 PCT_CALL_BOUND_S=300 "$VG" -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
        --show-leak-kinds=definite,indirect "$t" 2>&1); rc=$?
  printf '%s\n' "$out" | grep -v '^RESULT '
  res=$(printf '%s\n' "$out" | grep '^RESULT ' | tail -1)
  if [ -z "$res" ]; then
    echo "FAIL $t exited with status $rc before reporting"; f=1
  else
    p=$(echo "$res" | cut -d' ' -f2); f=$(echo "$res" | cut -d' ' -f3)
    if [ "$rc" -eq 99 ]; then echo "FAIL $t: valgrind reported errors"; f=$((f + 1)); fi
  fi
  echo "$p $f" > "$2"
}
pool_run "${PCT_JOBS:-1}" "$@"
echo "$pool_passed passed, $pool_failed failed"
[ "$pool_failed" -eq 0 ]

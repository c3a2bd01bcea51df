#!/bin/sh
# Runs each test program given, sums their RESULT lines, and ends with
# "N passed, N failed". A program that crashes counts as one failure.
# PCT_JOBS=N runs N programs at a time (default 1); the output keeps the
# order given (tests/pool.sh).
. "$(dirname "$0")/pool.sh"
run_one() {
  t=$1; p=0; f=0
  echo "== $t"
  out=$("$t" 2>&1); rc=$?
  printf '%s\n' "$out" | grep -v '^RESULT '
  res=$(printf '%s\n' "$out" | grep '^RESULT ' | tail -1)
  if [ -z "$res" ]; then
    echo "FAIL $t exited with status $rc before reporting"; f=1
  else
    p=$(echo "$res" | cut -d' ' -f2); f=$(echo "$res" | cut -d' ' -f3)
  fi
  echo "$p $f" > "$2"
}
pool_run "${PCT_JOBS:-1}" "$@"
echo "$pool_passed passed, $pool_failed failed"
[ "$pool_failed" -eq 0 ]

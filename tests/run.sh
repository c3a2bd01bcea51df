#!/bin/sh
# Runs each test program given, sums their RESULT lines, and ends with
# "N passed, N failed". A program that crashes counts as one failure.
passed=0; failed=0
for t in "$@"; do
  echo "== $t"
  out=$("$t" 2>&1); rc=$?
  printf '%s\n' "$out" | grep -v '^RESULT '
  res=$(printf '%s\n' "$out" | grep '^RESULT ' | tail -1)
  if [ -z "$res" ]; then
    echo "FAIL $t exited with status $rc before reporting"; failed=$((failed + 1))
  else
    p=$(echo "$res" | cut -d' ' -f2); f=$(echo "$res" | cut -d' ' -f3)
    passed=$((passed + p)); failed=$((failed + f))
  fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

# Sourced by tests/run.sh and tests/valgrind.sh. pool_run J TEST...: calls
# run_one TEST COUNTS for each test (it prints the test's section and writes
# "passed failed" to the file COUNTS), J at a time; the sections are printed
# in the order given, each once its test is done. Sets pool_passed and
# pool_failed. J = 1 runs the tests one after the other, printing as they go.
pool_run() {
  _j=$1; shift
  pool_passed=0; pool_failed=0
  _tmp=$(mktemp -d "${TMPDIR:-/tmp}/pct-pool.XXXXXX") || { echo "pool: mktemp failed"; pool_failed=1; return; }
  _n=0; _next=1
  for _t in "$@"; do
    _n=$((_n + 1))
    if [ "$_j" -le 1 ]; then
      run_one "$_t" "$_tmp/$_n.cnt"; : > "$_tmp/$_n.done"
    else
      while [ $((_n - 1 - $(ls "$_tmp" | grep -c '\.done$'))) -ge "$_j" ]; do sleep 1; pool_flush; done
      ( run_one "$_t" "$_tmp/$_n.cnt" > "$_tmp/$_n.out" 2>&1; : > "$_tmp/$_n.done" ) &
    fi
    pool_flush
  done
  while [ "$_next" -le "$_n" ]; do sleep 1; pool_flush; done
  wait
  rm -rf "$_tmp"
}

# prints the finished sections that come next in order, and adds their counts
pool_flush() {
  while [ "$_next" -le "$_n" ] && [ -f "$_tmp/$_next.done" ]; do
    [ -f "$_tmp/$_next.out" ] && cat "$_tmp/$_next.out"
    if [ -f "$_tmp/$_next.cnt" ]; then
      read _p _f < "$_tmp/$_next.cnt"
      pool_passed=$((pool_passed + _p)); pool_failed=$((pool_failed + _f))
    else
      echo "FAIL test $_next gave no counts"; pool_failed=$((pool_failed + 1))
    fi
    _next=$((_next + 1))
  done
}

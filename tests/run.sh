#!/bin/sh
# run.sh - runs every cmocka test program given as arguments, then every
# end-to-end script tests/e2e/*.sh, and ends with one summary line.
# Environment: SHIMMY (the binary), BUILD (build folder), PYTHON.
# Exit status 0 only when every test passed.
set -u
passed=0
failed=0
failed_names=""
log=$(mktemp)
trap 'rm -f "$log"' EXIT

count() { # $1 = pattern, sums the numbers in cmocka's summary lines
    sed -n "s/^\[  $1  \] \([0-9][0-9]*\) test.*/\1/p" "$log" | awk '{s += $1} END {print s + 0}'
}

for prog in "$@"; do
    echo "== $prog"
    "$prog" >"$log" 2>&1
    rc=$?
    cat "$log"
    p=$(count PASSED)
    f=$(count FAILED)
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1 # crashed or exited non-zero without a cmocka failure line
        echo "[  FAILED  ] $prog exited with status $rc"
    fi
    passed=$((passed + p))
    failed=$((failed + f))
    [ "$f" -eq 0 ] || failed_names="$failed_names $(basename "$prog")"
done

for script in tests/e2e/*.sh; do
    [ -f "$script" ] || continue
    case "$script" in */lib.sh) continue ;; esac
    echo "== $script"
    sh "$script" >"$log" 2>&1
    rc=$?
    cat "$log"
    p=$(grep -c '^\[       OK \]' "$log")
    f=$(grep -c '^\[  FAILED  \]' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1
        echo "[  FAILED  ] $script exited with status $rc"
    fi
    passed=$((passed + p))
    failed=$((failed + f))
    [ "$f" -eq 0 ] || failed_names="$failed_names $(basename "$script")"
done

echo
if [ "$failed" -eq 0 ]; then
    echo "shimmy test summary: $passed passed, 0 failed"
    exit 0
fi
echo "shimmy test summary: $passed passed, $failed failed (in:$failed_names)"
exit 1

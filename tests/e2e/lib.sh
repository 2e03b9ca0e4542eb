# lib.sh - helpers for the end-to-end scripts (sourced, POSIX sh).
# Each check prints "[       OK ] name" or "[  FAILED  ] name" (counted by run.sh).
# Environment: SHIMMY (binary, default build/shimmy), PYTHON.
: "${SHIMMY:=build/shimmy}"
: "${PYTHON:=/usr/bin/python3}"
E2E_TMP=$(mktemp -d)
trap 'rm -rf "$E2E_TMP"' EXIT
e2e_failures=0

ok()   { echo "[       OK ] $1"; }
fail() { echo "[  FAILED  ] $1"; e2e_failures=$((e2e_failures + 1)); }

# run_shimmy ARGS...: runs the binary, output in $E2E_TMP/out, $E2E_TMP/err, status in $rc
run_shimmy() {
    "$SHIMMY" "$@" >"$E2E_TMP/out" 2>"$E2E_TMP/err"
    rc=$?
}

# expect_status NAME STATUS ARGS...: the command exits with STATUS
expect_status() {
    name=$1; want=$2; shift 2
    run_shimmy "$@"
    if [ "$rc" -eq "$want" ]; then ok "$name"; else
        fail "$name (status $rc, expected $want)"; sed 's/^/    /' "$E2E_TMP/err" | head -5
    fi
}

# expect_error NAME STATUS REGEX ARGS...: exits with STATUS and stderr matches REGEX
expect_error() {
    name=$1; want=$2; regex=$3; shift 3
    run_shimmy "$@"
    if [ "$rc" -eq "$want" ] && grep -Eq -- "$regex" "$E2E_TMP/err"; then ok "$name"; else
        fail "$name (status $rc, expected $want and stderr matching '$regex')"
        sed 's/^/    /' "$E2E_TMP/err" | head -5
    fi
}

# expect_stdout NAME REGEX ARGS...: exits 0 and stdout matches REGEX
expect_stdout() {
    name=$1; regex=$2; shift 2
    run_shimmy "$@"
    if [ "$rc" -eq 0 ] && grep -Eq -- "$regex" "$E2E_TMP/out"; then ok "$name"; else
        fail "$name (status $rc, expected 0 and stdout matching '$regex')"
        sed 's/^/    /' "$E2E_TMP/err" | head -5
    fi
}

e2e_finish() { [ "$e2e_failures" -eq 0 ]; }

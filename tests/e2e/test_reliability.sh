# test_reliability.sh - the reproducers of tests/data/reliability/ (files that
# crashed, hung, exhausted memory or were refused wrongly; see the README
# there) and the inputs fuzzing ever failed on (tests/data/fuzz/<target>/):
# each gives its expected outcome within a time bound (timeout) and, in the
# release build, a memory bound (ulimit -v; the ASan build reserves terabytes
# of address space, so there the bound is ASan's own hard_rss_limit_mb).
. tests/e2e/lib.sh
R=tests/data/reliability
LIMIT_S=30
LIMIT_KB=1048576 # 1 GiB of address space
case "${ASAN_OPTIONS:-}" in
*detect_leaks*) ASAN=1; ASAN_OPTIONS="$ASAN_OPTIONS:hard_rss_limit_mb=1024"; export ASAN_OPTIONS ;;
*) ASAN=0 ;;
esac

# bounded ARGS...: runs shimmy within the bounds; output in $E2E_TMP/out, err; $rc
bounded() {
    if [ "$ASAN" = 1 ]; then
        timeout "$LIMIT_S" "$SHIMMY" "$@" >"$E2E_TMP/out" 2>"$E2E_TMP/err"
    else
        (ulimit -v "$LIMIT_KB"; exec timeout "$LIMIT_S" "$SHIMMY" "$@") \
            >"$E2E_TMP/out" 2>"$E2E_TMP/err"
    fi
    rc=$?
}

# refused NAME FILE REGEX: exit 1 with a message matching REGEX, no sanitizer report
refused() {
    bounded info "$2"
    if [ "$rc" -eq 1 ] && grep -Eq -- "$3" "$E2E_TMP/err" && ! grep -q "Sanitizer" "$E2E_TMP/err"
    then ok "$1"; else
        fail "$1 (status $rc, expected 1 and stderr matching '$3')"
        sed 's/^/    /' "$E2E_TMP/err" | head -8
    fi
}

# read_ok NAME FILE REGEX: exit 0 and stdout matching REGEX
read_ok() {
    bounded info "$2"
    if [ "$rc" -eq 0 ] && grep -Eq -- "$3" "$E2E_TMP/out"; then ok "$1"; else
        fail "$1 (status $rc, expected 0 and stdout matching '$3')"
        sed 's/^/    /' "$E2E_TMP/err" | head -8
    fi
}

refused "NaN in a MAT time vector: named, no use after free" \
    $R/mat-time-nan-use-after-free.mat "time vector 'time': sample 1 is nan, not a time"
refused "HDF5 signature at 512 in a v4 file: not taken for v7.3 (was 1.5 GB, 12 s)" \
    $R/mat-v4-hdf5-signature-1.5GB.mat "an HDF5 file, but not a MAT v7.3 file"
refused "HDF5 signature at 512, v4 record claiming 7299072x200: checked (was a hang)" \
    $R/mat-v4-hdf5-signature-hang.mat "variable 'sou': needs 11678515204 bytes, the file has only 3076 more"
refused "HDF5 signature at 512, corrupt v4 records: checked (was a 1.7 TB malloc)" \
    $R/mat-v4-hdf5-signature-huge-alloc.mat "v4 name is not NUL-terminated"
refused "v7.3: attribute message larger than its message: refused before libhdf5" \
    $R/mat-v73-libhdf5-segv.mat "corrupt HDF5 structure at '/#refs#/g': attribute message"
refused "v7.3: link name not terminated in its heap: refused before libhdf5" \
    $R/mat-v73-libhdf5-heap-overflow.mat "link name at heap offset 216 is not terminated inside the local heap"
refused "v7.3: corrupt object header: refused before matio allocates its dimensions" \
    $R/mat-v73-matio-huge-calloc.mat "corrupt HDF5 structure at '/#refs#/#/N': object-header message"
read_ok "v7 file with a MATLAB string object: the object skipped with a note" \
    $R/mat-v7-string-object-rejects-file.mat "^ACC_Y "
grep -q "variable 'c' (MATLAB object (string, table, datetime or other class)): skipped" \
    "$E2E_TMP/out" && ok "v7 string object: the note names it" || fail "v7 string object: the note names it"

# Many events: 14 (7 copies of flight228's two events) gave "panel 1: 16
# curves (at most 12)"; about 100 overflowed a heap buffer. The growth fits
# of more than 3 events now share one curve. Since issue 13 each copy is one
# event (it spans the clipped lateral stretch): 7 events, still more than 3.
"$PYTHON" tests/e2e/make_many_events.py 7 14.5 21 "$E2E_TMP/many.csv"
bounded analyse "$E2E_TMP/many.csv" --gear testdata/flight228.gear -o "$E2E_TMP/many"
if [ "$rc" -eq 0 ] && [ "$(grep -c '^event' "$E2E_TMP/out")" -eq 7 ] &&
    [ -s "$(ls "$E2E_TMP"/many/figures/*_amplitudes.svg 2>/dev/null | head -1)" ]; then
    ok "analyse: 7 events, the amplitude figure drawn (one shared growth-fit curve)"
else
    fail "analyse: 7 events (status $rc)"; sed 's/^/    /' "$E2E_TMP/err" | head -5
fi

# Every input a fuzz target ever failed on: never a crash, hang or sanitizer
# report; status 0 (read) or 1 (refused with a message naming the file).
for f in tests/data/fuzz/*/*; do
    [ -f "$f" ] || continue
    case "$f" in
    */gear/*) bounded info testdata/flight228.csv --gear "$f" ;; # a gear file
    *) bounded info "$f" ;;
    esac
    if { [ "$rc" -eq 0 ] || { [ "$rc" -eq 1 ] && grep -q "$f" "$E2E_TMP/err"; }; } &&
        ! grep -q "Sanitizer" "$E2E_TMP/err"; then
        ok "fuzz regression $f"
    else
        fail "fuzz regression $f (status $rc)"
        sed 's/^/    /' "$E2E_TMP/err" | head -8
    fi
done
e2e_finish

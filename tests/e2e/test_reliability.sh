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

run_shimmy info --json $R/mat-v73-function-handle-rejects-file.mat
if [ "$rc" -eq 0 ] && "$PYTHON" - "$E2E_TMP/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert [c["name"] for c in d["channels"]] == ["a1x2", "a2x1", "a2x2_1", "a2x2_2"], d["channels"]
assert any("'handle'" in n and "skipped" in n for n in d["notes"]), d["notes"]
PY
then ok "v7.3 file with a function handle: 4 channels read, the handle skipped with a note"
else fail "v7.3 file with a function handle (status $rc)"; fi

# MAT v7.3 as h5py and hdf5storage write it (tests/golden/make_h5py_mat.py):
# read as MATLAB's own files are; statistics against the generating formula.
for f in h5py_nullpad_v73 h5py_noclass_v73; do
    run_shimmy info --json tests/data/mat/$f.mat
    if [ "$rc" -eq 0 ] && "$PYTHON" - "$E2E_TMP/out" <<'PY'
import json, sys
import numpy as np
d = json.load(open(sys.argv[1]))
t = np.arange(512) / 1024.0
want = {"ACC_Y": np.sin(2 * np.pi * 13.1 * t), "ACC_X": np.cos(2 * np.pi * 13.1 * t)}
ch = {c["name"]: c for c in d["channels"]}
assert sorted(ch) == ["ACC_X", "ACC_Y"], sorted(ch)
for name, x in want.items():
    c = ch[name]
    assert c["samples"] == 512
    for key, v in (("min", x.min()), ("max", x.max()), ("mean", x.mean()),
                   ("rms", np.sqrt(np.mean(x * x)))):
        assert abs(c[key] - v) <= 1e-12 * max(1.0, abs(v)), (name, key, c[key], v)
assert abs(d["timebases"][0]["rate_hz"] - 1024.0) < 1e-9, d["timebases"][0]
PY
    then ok "h5py v7.3 ($f): channels, samples and time as written"
    else fail "h5py v7.3 ($f) (status $rc)"; sed 's/^/    /' "$E2E_TMP/err" | head -5; fi
done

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

# An output that names an input (by device and inode) is refused and the
# input is left as it was.
cp testdata/flight228.csv "$E2E_TMP/rec.csv"
cp testdata/flight228.gear "$E2E_TMP/g.gear"
ln -s rec.csv "$E2E_TMP/link.csv"
mkdir "$E2E_TMP/outdir"
cp testdata/flight228.csv "$E2E_TMP/outdir/inside.csv"
sum0=$(cksum <"$E2E_TMP/rec.csv"); gsum0=$(cksum <"$E2E_TMP/g.gear")
expect_error "identify -o naming the recording is refused" 1 \
    "-o .*rec.csv: this is the input .*rec.csv' \(the same file\)" \
    identify "$E2E_TMP/rec.csv" --gear "$E2E_TMP/g.gear" -o "$E2E_TMP/rec.csv"
expect_error "identify --json naming the gear file (another spelling) is refused" 1 \
    "--json .*: this is the input .*g.gear' \(the same file\)" \
    identify "$E2E_TMP/rec.csv" --gear "$E2E_TMP/g.gear" -o "$E2E_TMP/c.csv" \
    --json "$E2E_TMP/./g.gear"
expect_error "motion -o naming a symbolic link to the recording is refused" 1 \
    "this is the input .*rec.csv' \(the same file\)" \
    motion "$E2E_TMP/rec.csv" --gear "$E2E_TMP/g.gear" -o "$E2E_TMP/link.csv"
expect_error "analyse -o naming the folder that holds the recording is refused" 1 \
    "the input .*inside.csv' lies inside this folder" \
    analyse "$E2E_TMP/outdir/inside.csv" --gear "$E2E_TMP/g.gear" -o "$E2E_TMP/outdir" --force
if [ "$(cksum <"$E2E_TMP/rec.csv")" = "$sum0" ] && [ "$(cksum <"$E2E_TMP/g.gear")" = "$gsum0" ] &&
    [ -f "$E2E_TMP/outdir/inside.csv" ] && [ ! -e "$E2E_TMP/c.csv" ]; then
    ok "refused outputs: the inputs are unchanged, nothing written"
else
    fail "refused outputs: the inputs are unchanged, nothing written"
fi

# A full disk: every writer reports it (exit 1, "write failed"), leaves no
# output and no temporary file. As root a 256 KiB tmpfs filled to its last
# 4 KiB is the disk; otherwise `ulimit -f` (SIGXFSZ ignored, so writes past
# 4 KiB fail with EFBIG) stands in for it.
FULL="$E2E_TMP/full"
mkdir "$FULL"
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=256k tmpfs "$FULL" 2>/dev/null; then
    trap 'umount "$FULL"; rm -rf "$E2E_TMP"' EXIT
    full_run() {
        rm -rf "$FULL"/* "$FULL"/.[!.]*
        dd if=/dev/zero of="$FULL/.fill" bs=1024 count=252 2>/dev/null
        "$SHIMMY" "$@" >"$E2E_TMP/out" 2>"$E2E_TMP/err"
        rc=$?
        rm -f "$FULL/.fill"
    }
else
    full_run() {
        rm -rf "$FULL"/* "$FULL"/.[!.]*
        (trap '' XFSZ; ulimit -f 8; exec "$SHIMMY" "$@") >"$E2E_TMP/out" 2>"$E2E_TMP/err"
        rc=$?
    }
fi
# disk_full NAME OUTPUT ARGS...: ARGS fail on the full disk naming OUTPUT
disk_full() {
    name=$1; target=$2; shift 2
    full_run "$@"
    left=$(ls -A "$FULL")
    if [ "$rc" -eq 1 ] && grep -Eq "$target.*write failed|write failed.*$target" "$E2E_TMP/err" &&
        [ -z "$left" ]; then
        ok "full disk: $name"
    else
        fail "full disk: $name (status $rc, left: $left)"; sed 's/^/    /' "$E2E_TMP/err" | head -5
    fi
}
C="--a 0.085 --sigma 3a --tp 0.5a --lambda 50a"
disk_full "motion -o X.mat (MAT v5 by matio)" m.mat \
    motion testdata/flight228.csv --gear testdata/flight228.gear -o "$FULL/m.mat"
disk_full "motion -o X.csv" m.csv \
    motion testdata/flight228.csv --gear testdata/flight228.gear -o "$FULL/m.csv"
disk_full "simulate -o X.mat (MAT v5, not blamed on the gear file)" s.mat \
    simulate flight228 -o "$FULL/s.mat"
disk_full "simulate -o X.mat --format v73 (HDF5)" s.mat \
    simulate flight228 -o "$FULL/s.mat" --format v73
disk_full "simulate -o X.csv" s.csv simulate flight228 -o "$FULL/s.csv"
disk_full "circles -o X.pdf (PLplot cairo)" c.pdf circles $C -o "$FULL/c.pdf"
disk_full "circles -o X.svg (PLplot cairo)" c.svg circles $C -o "$FULL/c.svg"
disk_full "circles -o X.png" c.png circles $C -o "$FULL/c.png"
disk_full "identify -o X.csv" i.csv \
    identify testdata/flight228.csv --gear testdata/flight228.gear -o "$FULL/i.csv"
disk_full "analyse -o DIR (report folder)" "$FULL" \
    analyse testdata/flight228.csv --gear testdata/flight228.gear -o "$FULL/an"
# standard output on a full device
"$SHIMMY" info testdata/flight228.csv --json >/dev/full 2>"$E2E_TMP/err"; rc=$?
[ "$rc" -eq 1 ] && ok "full disk: info --json on a full stdout" ||
    fail "full disk: info --json on a full stdout (status $rc)"
"$SHIMMY" motion testdata/flight228.csv --gear testdata/flight228.gear -o - >/dev/full \
    2>"$E2E_TMP/err"; rc=$?
[ "$rc" -eq 1 ] && grep -q "standard output: write failed: No space left" "$E2E_TMP/err" &&
    ok "full disk: motion -o - on a full stdout" ||
    fail "full disk: motion -o - on a full stdout (status $rc)"

# Every input a fuzz target ever failed on: never a crash, hang or sanitizer
# error (ASan's warning that it failed an allocation, with allocator_may_return_null,
# is the NULL the release build gets); status 0 (read) or 1 (refused with a message
# naming the file).
for f in tests/data/fuzz/*/*; do
    [ -f "$f" ] || continue
    case "$f" in
    */gear/*) bounded info testdata/flight228.csv --gear "$f" ;; # a gear file
    */model/*) continue ;; # no command reads a model file yet (none has failed)
    */roundtrip/*) continue ;; # replayed by tests/ingest/test_fuzz_regress.c
    *) bounded info "$f" ;;
    esac
    if { [ "$rc" -eq 0 ] || { [ "$rc" -eq 1 ] && grep -q "$f" "$E2E_TMP/err"; }; } &&
        ! grep -Eq "ERROR: [A-Za-z]*Sanitizer|runtime error:" "$E2E_TMP/err"; then
        ok "fuzz regression $f"
    else
        fail "fuzz regression $f (status $rc)"
        sed 's/^/    /' "$E2E_TMP/err" | head -8
    fi
done
e2e_finish

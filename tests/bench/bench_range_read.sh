#!/bin/sh
# bench_range_read.sh - memory and time of loading a 120 s range of the
# one-hour record (3600 s x 2048 Hz x 8 channels, MAT v5 with a time vector:
# the record of bench_identify_hour.sh, written once by
# build/bench/gen_identify) with ingest_load_range, beside probing its span
# (ingest_probe_span) and loading the whole record (ingest_load), each
# under /usr/bin/time -v (peak resident set, wall and CPU time). The range
# reading keeps the time base (the time vector is read whole, 59 MB, to be
# regularised as the whole load regularises it) and the range's rows of
# every channel, so its peak is the time base's, not the record's; and the
# reading of a segmented analysis in one process (the probe, then the 30
# ranges of 120 s in turn). The same
# record as MAT v7.3 (written once by bench_range_read's v73 mode) and as
# v7 compressed (once, by SciPy's savemat when PYTHON has it) is measured
# the same way. Fails when a range's checksum differs from the whole load
# cropped to the same range, or when a range needs more than half the whole
# load's peak. Last, `shimmy identify --from 25 --to 145` on the record
# (the command reads by range). Environment: BUILD, SHIMMY, PYTHON (default
# /usr/bin/python3).
set -u
BUILD=${BUILD:-build}
dir=$BUILD/bench
bin=$dir/bench_range_read
gen=$dir/gen_identify
rec=$dir/identify_hour.mat
gear=$dir/identify_hour.gear
range=1800:1920
if [ ! -x "$bin" ] || [ ! -x "$gen" ]; then
    echo "bench_range_read: $bin or $gen missing (make bench builds them)"; exit 1
fi
if [ ! -f "$rec" ] || [ ! -f "$gear" ]; then
    echo "bench_range_read: generating $rec (once, about a minute)"
    "$gen" "$rec" 3600 || exit 1
fi
PYTHON=${PYTHON:-/usr/bin/python3}
v73=$dir/identify_hour_v73.mat
v7=$dir/identify_hour_v7.mat
if [ ! -f "$v73" ]; then
    echo "bench_range_read: writing $v73 (once)"
    "$bin" "$rec" - v73 "$v73" || exit 1
fi
if [ ! -f "$v7" ] && "$PYTHON" -c 'import scipy.io' 2>/dev/null; then
    echo "bench_range_read: writing $v7 (once, SciPy savemat with compression)"
    "$PYTHON" -c 'import sys, scipy.io as s
d = {k: v for k, v in s.loadmat(sys.argv[1]).items() if not k.startswith("__")}
s.savemat(sys.argv[2] + ".tmp", d, do_compression=True, format="5")' "$rec" "$v7" &&
        mv "$v7.tmp" "$v7" || rm -f "$v7.tmp"
fi
# run NAME ARGS...: one measured load; prints its line, leaves NAME.out/.time
run() {
    name=$1
    shift
    /usr/bin/time -v -o "$dir/range_read_$name.time" "$bin" "$@" \
        >"$dir/range_read_$name.out" 2>&1 ||
        { echo "FAIL: bench_range_read $*"; cat "$dir/range_read_$name.out"; exit 1; }
    t=$dir/range_read_$name.time
    awk -v n="$name" -v kb="$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$t")" \
        -v w="$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$t")" \
        -v u="$(sed -n 's/.*User time (seconds): //p' "$t")" \
        -v s="$(sed -n 's/.*System time (seconds): //p' "$t")" 'BEGIN {
        printf "    %-32s peak %5.0f MB, wall %s, CPU %.2f s\n", n, kb / 1024, w, u + s }'
}
peak() { sed -n 's/.*Maximum resident set size (kbytes): //p' "$dir/range_read_$1.time"; }
status=0
for f in "$rec" "$v73" "$v7"; do
    [ -f "$f" ] || continue
    cat "$f" >/dev/null # into the page cache
    k=$(basename "$f" .mat)
    echo "$(basename "$f") ($(du -m "$f" | cut -f1) MB; load average" \
         "$(cut -d' ' -f1-3 /proc/loadavg)):"
    run "$k probe" "$f" "$gear" probe
    run "$k range $range s" "$f" "$gear" range "$range"
    run "$k whole" "$f" "$gear" whole
    run "$k whole, cropped to $range s" "$f" "$gear" crop "$range"
    run "$k probe + 30 ranges of 120 s" "$f" "$gear" segments 120
    sed 's/^/      /' "$dir/range_read_$k probe.out"
    got=$(sed -n 's/^loaded: //p' "$dir/range_read_$k range $range s.out")
    want=$(sed -n 's/^loaded: //p' "$dir/range_read_$k whole, cropped to $range s.out")
    echo "      range: $got"
    if [ "$got" != "$want" ]; then
        echo "FAIL: the whole load cropped gives $want"; status=1
    fi
    awk -v r="$(peak "$k range $range s")" -v w="$(peak "$k whole")" 'BEGIN {
        printf "    range / whole peak: %.2f (the 120 s of 8 channels alone: %.0f MB)\n",
               r / w, 120 * 2048 * 8 * 8 / 1048576
        exit !(r <= 0.5 * w) }' || status=1
done
# what it gives a command: shimmy identify on 120 s of the record
SHIMMY=${SHIMMY:-$BUILD/shimmy}
if [ -x "$SHIMMY" ]; then
    /usr/bin/time -v -o "$dir/range_read_identify.time" "$SHIMMY" identify "$rec" --gear "$gear" \
        --from 25 --to 145 -o "$dir/range_read_identify.csv" >"$dir/range_read_identify.out" 2>&1 ||
        { echo "FAIL: shimmy identify --from 25 --to 145"; status=1; }
    t=$dir/range_read_identify.time
    awk -v kb="$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$t")" \
        -v w="$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$t")" \
        -v u="$(sed -n 's/.*User time (seconds): //p' "$t")" \
        -v s="$(sed -n 's/.*System time (seconds): //p' "$t")" 'BEGIN {
        printf "shimmy identify --from 25 --to 145 on the one-hour record: peak %.0f MB, " \
               "wall %s, CPU %.2f s\n", kb / 1024, w, u + s }'
fi
[ $status -eq 0 ] && { echo "PASS"; exit 0; }
echo "FAIL"
exit 1

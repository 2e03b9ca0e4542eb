#!/bin/sh
# bench_range_read.sh - memory and time of loading a 120 s range of the
# one-hour record (3600 s x 2048 Hz x 8 channels, MAT v5 with a time vector:
# the record of bench_identify_hour.sh, written once by
# build/bench/gen_identify) with ingest_load_range, beside probing its span
# (ingest_probe_span) and loading the whole record (ingest_load), each
# under /usr/bin/time -v (peak resident set, wall and CPU time). The range
# reading keeps the time base (the time vector is read whole, 59 MB, to be
# regularised as the whole load regularises it) and the range's rows of
# every channel, so its peak is the time base's, not the record's. Fails
# when the range's checksum differs from the whole load cropped to the same
# range, or when the range needs more than half the whole load's peak.
# Environment: BUILD.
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
cat "$rec" >/dev/null # into the page cache
echo "loading the one-hour record (MAT $(du -m "$rec" | cut -f1) MB; load average" \
     "$(cut -d' ' -f1-3 /proc/loadavg)):"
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
        printf "  %-34s peak %5.0f MB, wall %s, CPU %.2f s\n", n, kb / 1024, w, u + s }'
}
peak() { sed -n 's/.*Maximum resident set size (kbytes): //p' "$dir/range_read_$1.time"; }
run probe "$rec" "$gear" probe
run "range $range s" "$rec" "$gear" range "$range"
run "whole" "$rec" "$gear" whole
run "whole, then crop to $range s" "$rec" "$gear" crop "$range"
sed 's/^/    /' "$dir/range_read_probe.out"
status=0
got=$(sed -n 's/^loaded: //p' "$dir/range_read_range $range s.out")
want=$(sed -n 's/^loaded: //p' "$dir/range_read_whole, then crop to $range s.out")
echo "    range: $got"
if [ "$got" != "$want" ]; then
    echo "FAIL: the whole load cropped gives $want"; status=1
fi
awk -v r="$(peak "range $range s")" -v w="$(peak whole)" 'BEGIN {
    printf "  range / whole peak: %.2f (the 120 s of 8 channels alone: %.0f MB)\n", r / w,
           120 * 2048 * 8 * 8 / 1048576
    exit !(r <= 0.5 * w) }' || status=1
[ $status -eq 0 ] && { echo "PASS"; exit 0; }
echo "FAIL"
exit 1

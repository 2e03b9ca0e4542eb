#!/bin/sh
# bench_identify_hour.sh - peak memory and time of `shimmy identify` on long
# records at 2048 Hz with 8 channels (MAT v5), processed in segments
# (identify/segmented.h, the default for records of 600 s and more: cores of
# 300 s, pad 5.5 s at each side): a 600 s and a 3600 s record (about 90 and
# 530 MB, written once by build/bench/gen_identify OUT.mat DURATION: the
# identify benchmark's roll-out, the braking ending at 55 s, then quiet roll
# at 20 m/s), from /usr/bin/time -v. Prints for each the peak resident set,
# the bytes per sample of the record and the number of segments, then the
# ratio of the two peaks: in segments the working set is one segment's
# recording, motion and axis re-run plus the record's window table (about
# 0.4 kB per 0.09 s hop), so the peak should not grow with the record once
# ingest_load_range reads only the range (where it loads the whole file and
# crops it, the peak is that of the whole recording read, about 0.5 of the
# whole analysis'). Measured (2 cores, load average 5-7): whole-file loads
# 291 and 699 MB (ratio 2.4); with the range reading of MAT files 195 and
# 218 MB (ratio 1.12: the window table), CPU 3.7 and 18.6 s; the 3600 s
# record whole 1740 MB, 57.8 s CPU. BENCH_WHOLE=1 also runs the 3600 s record whole
# (--segment 0: 1745 MiB before segments). Fails when a run fails or a
# verdict is not shimmy. Environment: BUILD, SHIMMY, BENCH_WHOLE.
set -u
BUILD=${BUILD:-build}
SHIMMY=${SHIMMY:-$BUILD/shimmy}
dir=$BUILD/bench
gen=$dir/gen_identify
status=0

if [ ! -x "$gen" ] || [ ! -x "$SHIMMY" ]; then
    echo "bench_identify_hour: $gen or $SHIMMY missing (run make bench)"; exit 1
fi

# run NAME DURATION_S [ARGS...]: prints one record's figures; sets peak_kb
run() {
    name=$1 dur=$2
    shift 2
    rec=$dir/$name.mat gear=$dir/$name.gear
    if [ ! -f "$rec" ] || [ ! -f "$gear" ]; then
        echo "bench_identify_hour: generating $rec (once)"
        "$gen" "$rec" "$dur" || exit 1
    fi
    cat "$rec" >/dev/null # into the page cache
    /usr/bin/time -v -o "$dir/$name.time" "$SHIMMY" identify "$rec" --gear "$gear" \
        -o "$dir/$name.char.csv" --json "$dir/$name.json" "$@" >"$dir/$name.out" 2>&1 ||
        { echo "FAIL: shimmy identify did not run on $rec"; cat "$dir/$name.out"; status=1; return; }
    peak_kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$dir/$name.time")
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$dir/$name.time")
    user=$(sed -n 's/.*User time (seconds): //p' "$dir/$name.time")
    sys=$(sed -n 's/.*System time (seconds): //p' "$dir/$name.time")
    verdict=$(sed -n 's/^verdict: //p' "$dir/$name.out")
    segs=$(sed -n 's/.*"n_segments": \([0-9]*\).*/\1/p' "$dir/$name.json" | head -1)
    args="$*"
    echo "shimmy identify ${args:-(automatic segments)}, ${dur} s x 2048 Hz x 8 channels (MAT $(du -mL "$rec" | cut -f1) MB," \
         "${segs:-?} segment(s); load average $(cut -d' ' -f1-3 /proc/loadavg)):"
    awk -v kb="$peak_kb" -v n="$((dur * 2048 + 1))" -v w="$wall" -v u="$user" -v s="$sys" 'BEGIN {
        printf "  peak resident set %.0f MB (%.0f bytes per sample of the record); the " \
               "record'"'"'s channels alone %.0f MB\n", kb / 1024, kb * 1024 / n, n * 64 / 1048576
        printf "  wall %s, CPU %.1f s (user %s, system %s)\n", w, u + s, u, s
    }'
    echo "  verdict: $verdict"
    [ "$verdict" = shimmy ] || { echo "FAIL: verdict $verdict, expected shimmy"; status=1; }
}

run identify_600s 600
peak600=${peak_kb:-0}
run identify_hour 3600
peak3600=${peak_kb:-0}
awk -v a="$peak600" -v b="$peak3600" 'BEGIN {
    if (a > 0) printf "peak 3600 s / peak 600 s: %.2f (the record is 6x longer)\n", b / a }'
if [ "${BENCH_WHOLE:-0}" = 1 ]; then
    run identify_hour 3600 --segment 0
fi
[ "$status" -eq 0 ] && echo "PASS" || echo "FAIL"
exit $status

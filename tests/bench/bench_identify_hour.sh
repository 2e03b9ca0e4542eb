#!/bin/sh
# bench_identify_hour.sh - peak memory and time of `shimmy identify` on a
# one-hour record at 2048 Hz with 8 channels (MAT v5, about 530 MB, written
# once by build/bench/gen_identify OUT.mat 3600: the identify benchmark's
# roll-out, the braking ending at 55 s, then quiet roll at 20 m/s), from
# /usr/bin/time -v. Prints the peak resident set beside the size of the
# loaded channels (samples x channels x 8 bytes), and the bytes per sample
# of the record: the recording is read whole and the motion of the analysis
# is kept whole (and that of its axis-sensitivity re-run while it runs), so
# the peak grows with the record; the integration works in pieces
# (identify/motion.h, piece_s). Fails when the run fails or the verdict is
# not shimmy. Environment: BUILD, SHIMMY.
set -u
BUILD=${BUILD:-build}
SHIMMY=${SHIMMY:-$BUILD/shimmy}
dir=$BUILD/bench
rec=$dir/identify_hour.mat
gear=$dir/identify_hour.gear
gen=$dir/gen_identify

if [ ! -x "$gen" ] || [ ! -x "$SHIMMY" ]; then
    echo "bench_identify_hour: $gen or $SHIMMY missing (run make bench)"; exit 1
fi
if [ ! -f "$rec" ] || [ ! -f "$gear" ]; then
    echo "bench_identify_hour: generating $rec (once, about a minute)"
    "$gen" "$rec" 3600 || exit 1
fi
cat "$rec" >/dev/null # into the page cache
/usr/bin/time -v -o "$dir/identify_hour.time" "$SHIMMY" identify "$rec" --gear "$gear" \
    -o "$dir/identify_hour.char.csv" --json "$dir/identify_hour.json" \
    >"$dir/identify_hour.out" 2>&1 ||
    { echo "FAIL: shimmy identify did not run"; cat "$dir/identify_hour.out"; exit 1; }
rss_kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$dir/identify_hour.time")
wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$dir/identify_hour.time")
user=$(sed -n 's/.*User time (seconds): //p' "$dir/identify_hour.time")
sys=$(sed -n 's/.*System time (seconds): //p' "$dir/identify_hour.time")
verdict=$(sed -n 's/^verdict: //p' "$dir/identify_hour.out")
n=$((3600 * 2048 + 1))
echo "shimmy identify, 3600 s x 2048 Hz x 8 channels (MAT $(du -m "$rec" | cut -f1) MB)" \
     "(load average $(cut -d' ' -f1-3 /proc/loadavg)):"
awk -v kb="$rss_kb" -v n="$n" -v w="$wall" -v u="$user" -v s="$sys" 'BEGIN {
    rec = n * 8 * 8 / 1048576
    printf "  peak resident set %.0f MB (%.0f bytes per sample of the record); the loaded " \
           "channels alone %.0f MB\n", kb / 1024, kb * 1024 / n, rec
    printf "  wall %s, CPU %.1f s (user %s, system %s)\n", w, u + s, u, s
}'
echo "  verdict: $verdict"
[ "$verdict" = shimmy ] && { echo "PASS"; exit 0; }
echo "FAIL"
exit 1

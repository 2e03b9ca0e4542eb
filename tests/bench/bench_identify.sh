#!/bin/sh
# bench_identify.sh - `shimmy identify` on a 60 s, 2048 Hz, 8-channel
# recording (CSV, about 20 MB, written by build/bench/gen_identify: the shimmy
# scenario stretched, see tests/bench/gen_identify.c) against the NumPy/SciPy
# pipeline doing the same steps (tests/bench/reference_pipeline.py: read,
# kinematic least squares, AR padding and sosfiltfilt double integration,
# the same windows, the same joint damped-sinusoid fit by
# scipy.optimize.least_squares, straight-tangent W by eq. 2.22), side by
# side in one run, both timed from the file's reading on, median of RUNS runs.
# Target (issue 6): at least 5x faster.
#
# That the reference does the same work is checked in the same run: the same
# number of windows as the tool's summary, and, on the windows of the event,
# the same f, growth, eta, xi and W_straight_tangent as the tool's table
# (relative difference below 1e-5: the same fit model converging to the same
# minimum); the tool's verdict on the recording is shimmy.
# Environment: BUILD (build folder), SHIMMY (binary), PYTHON, RUNS (3).
set -u
BUILD=${BUILD:-build}
SHIMMY=${SHIMMY:-$BUILD/shimmy}
PYTHON=${PYTHON:-/usr/bin/python3}
RUNS=${RUNS:-3}
dir=$BUILD/bench
rec=$dir/identify_bench.csv
gear=$dir/identify_bench.gear
gen=$dir/gen_identify

if [ ! -x "$gen" ] || [ ! -x "$SHIMMY" ]; then
    echo "bench_identify: $gen or $SHIMMY missing (run make bench)"; exit 1
fi
if [ ! -f "$rec" ] || [ ! -f "$gear" ]; then
    echo "bench_identify: generating $rec (once)"
    "$gen" "$rec" || exit 1
fi
cat "$rec" >/dev/null # into the page cache, for both alike

# shimmy: RUNS runs, median wall time (the run writes the table and summary)
shimmy_times=""
i=0
while [ "$i" -lt "$RUNS" ]; do
    t0=$(date +%s.%N)
    "$SHIMMY" identify "$rec" --gear "$gear" -o "$dir/identify_bench.char.csv" \
        --json "$dir/identify_bench.json" >"$dir/identify_bench.out" 2>&1 ||
        { echo "FAIL: shimmy identify did not run"; cat "$dir/identify_bench.out"; exit 1; }
    t1=$(date +%s.%N)
    shimmy_times="$shimmy_times $(echo "$t0 $t1" | awk '{printf "%.6f", $2 - $1}')"
    i=$((i + 1))
done
c_s=$(echo "$shimmy_times" | tr ' ' '\n' | grep . | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')

py_line=$("$PYTHON" tests/bench/reference_pipeline.py "$rec" "$gear" --runs "$RUNS" \
    --out "$dir/identify_bench.ref.csv") || { echo "FAIL: the reference pipeline failed"; exit 1; }
py_s=$(echo "$py_line" | awk '{print $1}')
py_windows=$(echo "$py_line" | awk '{print $2}')

# the same work: windows, fit results on the event, verdict
same=$("$PYTHON" - "$dir/identify_bench.char.csv" "$dir/identify_bench.json" \
    "$dir/identify_bench.ref.csv" "$py_windows" <<'PY'
import json, sys
import numpy as np, pandas as pd
tool, summ, ref = pd.read_csv(sys.argv[1]), json.load(open(sys.argv[2])), pd.read_csv(sys.argv[3])
nw = int(sys.argv[4])
ok = nw == summ["windows"]["count"] == len(tool) and \
    np.max(np.abs(tool.t_mid_s - ref.t_mid_s)) < 1e-6
ev = (tool.present == 1) & (tool.usable == 1)
worst = 0.0
for c in ("f_hz", "growth_per_s", "eta_m", "xi_deg", "W_straight_tangent"):
    worst = max(worst, float(np.max(np.abs(tool[c][ev] - ref[c][ev]) / np.abs(tool[c][ev]))))
ok = ok and ev.sum() >= 10 and worst < 1e-5 and summ["verdict"] == "shimmy"
print("%s %d %d %.1e %s" % ("yes" if ok else "no", nw, ev.sum(), worst, summ["verdict"]))
PY
) || same="no ? ? ? ?"
set -- $same
echo "shimmy identify, 60 s x 2048 Hz x 8 channels (CSV $(du -m "$rec" | cut -f1) MB), median of $RUNS runs:"
echo "  shimmy identify:         $c_s s (runs:$shimmy_times)"
echo "  NumPy/SciPy reference:   $py_s s"
echo "  same work: $2 windows each; on the $3 event windows max relative difference" \
     "of f, g, eta, xi, W: $4; verdict $5"
awk -v c="$c_s" -v p="$py_s" -v same="$1" 'BEGIN {
    r = p / c
    printf "  speed-up: %.1fx (target >= 5x)\n", r
    if (same != "yes") { print "FAIL (the reference did not do the same work)"; exit 1 }
    if (r >= 5) { print "PASS"; exit 0 }
    print "FAIL"; exit 1
}'

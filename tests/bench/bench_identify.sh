#!/bin/sh
# bench_identify.sh - `shimmy identify` on a 60 s, 2048 Hz, 8-channel
# recording (CSV, about 20 MB, written by build/bench/gen_identify: the shimmy
# scenario stretched, see tests/bench/gen_identify.c) against the NumPy/SciPy
# pipeline doing the same steps (tests/bench/reference_pipeline.py: read,
# kinematic least squares, AR padding and sosfiltfilt double integration,
# the same windows, the same joint damped-sinusoid fit by
# scipy.optimize.least_squares, straight-tangent W by eq. 2.22), side by
# side in one run, both timed from the file's reading on: the least wall time
# of RUNS runs (the machine may be shared: the minimum is the run least
# disturbed; the load average is printed beside), and the least CPU time
# (user + system, all threads) of a run as a load-independent figure.
# Target (issue 17): at least 15x faster in wall time (issue 6: 5x; 8x
# before the spectral gate and the fit threads).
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
RUNS=${RUNS:-5}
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

# shimmy: RUNS runs, least wall and CPU time (the run writes the table and summary)
shimmy_times=""
shimmy_cpu=""
i=0
while [ "$i" -lt "$RUNS" ]; do
    /usr/bin/time -f "%e %U %S" -o "$dir/identify_bench.time" \
        "$SHIMMY" identify "$rec" --gear "$gear" -o "$dir/identify_bench.char.csv" \
        --json "$dir/identify_bench.json" >"$dir/identify_bench.out" 2>&1 ||
        { echo "FAIL: shimmy identify did not run"; cat "$dir/identify_bench.out"; exit 1; }
    set -- $(tail -1 "$dir/identify_bench.time")
    shimmy_times="$shimmy_times $1"
    shimmy_cpu="$shimmy_cpu $(echo "$2 $3" | awk '{printf "%.2f", $1 + $2}')"
    i=$((i + 1))
done
minof() { echo "$1" | tr ' ' '\n' | grep . | sort -g | head -1; }
c_s=$(minof "$shimmy_times")
c_cpu=$(minof "$shimmy_cpu")

py_line=$("$PYTHON" tests/bench/reference_pipeline.py "$rec" "$gear" --runs "$RUNS" \
    --out "$dir/identify_bench.ref.csv") || { echo "FAIL: the reference pipeline failed"; exit 1; }
py_s=$(echo "$py_line" | awk '{print $3}')
py_cpu=$(echo "$py_line" | awk '{print $4}')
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
gated=$("$PYTHON" -c 'import json, sys; print(json.load(open(sys.argv[1]))["windows"].get("gated", 0))' \
    "$dir/identify_bench.json")
echo "shimmy identify, 60 s x 2048 Hz x 8 channels (CSV $(du -m "$rec" | cut -f1) MB), least of $RUNS runs" \
     "(load average $(cut -d' ' -f1-3 /proc/loadavg), $(getconf _NPROCESSORS_ONLN) CPUs):"
echo "  shimmy identify:         $c_s s wall, $c_cpu s CPU (wall:$shimmy_times; CPU:$shimmy_cpu)"
echo "  NumPy/SciPy reference:   $py_s s wall, $py_cpu s CPU"
echo "  same work: $2 windows each ($gated of them not fitted by shimmy's spectral gate: no" \
     "oscillation possible); on the $3 event windows max relative difference" \
     "of f, g, eta, xi, W: $4; verdict $5"
awk -v c="$c_s" -v p="$py_s" -v cc="$c_cpu" -v pc="$py_cpu" -v same="$1" 'BEGIN {
    r = p / c
    printf "  speed-up: %.1fx wall (target >= 15x), %.1fx CPU\n", r, pc / cc
    if (same != "yes") { print "FAIL (the reference did not do the same work)"; exit 1 }
    if (r >= 15) { print "PASS"; exit 0 }
    print "FAIL"; exit 1
}'

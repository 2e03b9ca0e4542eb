#!/bin/sh
# bench_info.sh - `shimmy info` as a whole process against pandas.read_csv
# alone, side by side in one run, on two files of 1e6 rows (a time column
# and 8 channels, %.9g, about 100 MB): the CSV bench file (sinusoids and
# noise, tests/bench/gen_csv.c) and one of normally distributed values
# (NumPy, seed 0).
#
# Target (the real-recordings issue): shimmy info at least 2.5x faster than
# pandas.read_csv on each file. Each runs twice, alternately; the best time
# counts (the machine may be shared). Prints PASS/FAIL; exits 1 if a target
# fails. Environment: SHIMMY, BUILD, PYTHON.
set -u
BUILD=${BUILD:-build}
SHIMMY=${SHIMMY:-$BUILD/shimmy}
PYTHON=${PYTHON:-/usr/bin/python3}
gen=$BUILD/bench/gen_csv
a=$BUILD/bench/info_bench.csv
b=$BUILD/bench/info_normal.csv

if ! "$PYTHON" -c 'import pandas, numpy' 2>/dev/null; then
    echo "SKIP: bench_info: pandas and NumPy are not available to $PYTHON"
    exit 0
fi
if [ ! -f "$a" ]; then
    echo "bench_info: generating $a (once)"
    "$gen" "$a.tmp" 1000000 && mv "$a.tmp" "$a" || exit 1
fi
if [ ! -f "$b" ]; then
    echo "bench_info: generating $b (once)"
    "$PYTHON" - "$b.tmp" <<'PY' && mv "$b.tmp" "$b" || exit 1
import sys
import numpy as np
n = 1000000
x = np.random.default_rng(0).normal(size=(n, 8))
t = np.arange(n) / 2048.0
hdr = ",".join(["time [s]"] + ["CH%d [g]" % k for k in range(8)])
np.savetxt(sys.argv[1], np.column_stack([t, x]), fmt="%.9g", delimiter=",", header=hdr,
           comments="")
PY
fi

shimmy_time() { # FILE: seconds of one `shimmy info FILE` process
    "$PYTHON" - "$SHIMMY" "$1" <<'PY'
import subprocess, sys, time
t = time.perf_counter()
p = subprocess.run([sys.argv[1], "info", sys.argv[2]], stdout=subprocess.DEVNULL)
dt = time.perf_counter() - t
if p.returncode != 0:
    sys.exit(1)
print("%.3f" % dt)
PY
}
pandas_time() { # FILE: seconds of pandas.read_csv alone (interpreter start excluded)
    "$PYTHON" - "$1" <<'PY'
import sys, time
import pandas
t = time.perf_counter()
pandas.read_csv(sys.argv[1])
print("%.3f" % (time.perf_counter() - t))
PY
}

status=0
for f in "$a" "$b"; do
    cat "$f" >/dev/null # into the page cache, for both alike
    best_s=""
    best_p=""
    for round in 1 2; do
        s=$(shimmy_time "$f") || { echo "FAIL: shimmy info $f failed"; exit 1; }
        p=$(pandas_time "$f") || { echo "FAIL: pandas.read_csv $f failed"; exit 1; }
        echo "$(basename "$f") round $round: shimmy info ${s} s (whole process), pandas.read_csv ${p} s"
        best_s=$(awk -v x="$s" -v y="$best_s" 'BEGIN { print (y == "" || x < y) ? x : y }')
        best_p=$(awk -v x="$p" -v y="$best_p" 'BEGIN { print (y == "" || x < y) ? x : y }')
    done
    ratio=$(awk -v s="$best_s" -v p="$best_p" 'BEGIN { printf "%.2f", p / s }')
    if awk -v r="$ratio" 'BEGIN { exit !(r >= 2.5) }'; then v=PASS; else v=FAIL; status=1; fi
    echo "$v: $(basename "$f"): pandas.read_csv $best_p s / shimmy info $best_s s = ${ratio}x (target >= 2.5x)"
done
exit $status

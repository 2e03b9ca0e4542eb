#!/bin/sh
# bench_info.sh - `shimmy info` as a whole process against pandas.read_csv
# alone, side by side in one run, on two files of 1e6 rows (a time column
# and 8 channels, %.9g, about 100 MB): the CSV bench file (sinusoids and
# noise, tests/bench/gen_csv.c) and one of normally distributed values
# (NumPy, seed 0).
#
# Target (the real-recordings issue): shimmy info at least 2.5x faster than
# pandas.read_csv on each file. The two run alternately, ROUNDS times each
# (default 5); the best time of each counts (the machine may be shared: the
# load average is printed before and after, and shimmy's CPU time, user +
# system, and pandas' process CPU time, which load changes less than wall
# time). Prints PASS/FAIL; exits 1
# if a target fails. Environment: SHIMMY, BUILD, PYTHON, ROUNDS.
set -u
BUILD=${BUILD:-build}
SHIMMY=${SHIMMY:-$BUILD/shimmy}
PYTHON=${PYTHON:-/usr/bin/python3}
ROUNDS=${ROUNDS:-5}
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

shimmy_time() { # FILE: "wall cpu" seconds of one `shimmy info FILE` process
    "$PYTHON" - "$SHIMMY" "$1" <<'PY'
import os, subprocess, sys, time
c = os.times()
t = time.perf_counter()
p = subprocess.run([sys.argv[1], "info", sys.argv[2]], stdout=subprocess.DEVNULL)
dt = time.perf_counter() - t
e = os.times()
if p.returncode != 0:
    sys.exit(1)
print("%.3f %.3f" % (dt, (e.children_user - c.children_user) + (e.children_system - c.children_system)))
PY
}
pandas_time() { # FILE: "wall cpu" seconds of pandas.read_csv alone (interpreter start excluded)
    "$PYTHON" - "$1" <<'PY'
import sys, time
import pandas
t = time.perf_counter()
c = time.process_time()
pandas.read_csv(sys.argv[1])
print("%.3f %.3f" % (time.perf_counter() - t, time.process_time() - c))
PY
}

load() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?"; }

status=0
echo "bench_info: load average $(load) (1, 5, 15 min) at the start; $ROUNDS rounds"
for f in "$a" "$b"; do
    cat "$f" >/dev/null # into the page cache, for both alike
    best_s=""
    best_p=""
    best_c=""
    best_q=""
    round=1
    while [ "$round" -le "$ROUNDS" ]; do
        sc=$(shimmy_time "$f") || { echo "FAIL: shimmy info $f failed"; exit 1; }
        pc=$(pandas_time "$f") || { echo "FAIL: pandas.read_csv $f failed"; exit 1; }
        s=${sc% *}
        c=${sc#* }
        p=${pc% *}
        q=${pc#* }
        echo "$(basename "$f") round $round: shimmy info ${s} s (whole process; CPU ${c} s), pandas.read_csv ${p} s (CPU ${q} s)"
        best_s=$(awk -v x="$s" -v y="$best_s" 'BEGIN { print (y == "" || x < y) ? x : y }')
        best_p=$(awk -v x="$p" -v y="$best_p" 'BEGIN { print (y == "" || x < y) ? x : y }')
        best_c=$(awk -v x="$c" -v y="$best_c" 'BEGIN { print (y == "" || x < y) ? x : y }')
        best_q=$(awk -v x="$q" -v y="$best_q" 'BEGIN { print (y == "" || x < y) ? x : y }')
        round=$((round + 1))
    done
    ratio=$(awk -v s="$best_s" -v p="$best_p" 'BEGIN { printf "%.2f", p / s }')
    if awk -v r="$ratio" 'BEGIN { exit !(r >= 2.5) }'; then v=PASS; else v=FAIL; status=1; fi
    echo "$v: $(basename "$f"): pandas.read_csv $best_p s / shimmy info $best_s s = ${ratio}x (target >= 2.5x); CPU: pandas $best_q s, shimmy $best_c s"
done
echo "bench_info: load average $(load) at the end"
exit $status

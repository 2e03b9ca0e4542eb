#!/bin/sh
# bench_csv.sh - CSV ingest: ingest_read_csv against pandas.read_csv on the
# same generated file (2 million rows, a time column and 8 channels written
# with %.9g, about 210 MB), side by side in one run.
#
# Targets (issue 2): at least 2x faster than pandas.read_csv, and peak RSS at
# most 1.3x the decoded doubles (rows x 9 columns x 8 bytes). Each reader runs
# twice, alternately, and its best time counts (the machine may be shared).
# Prints PASS/FAIL per target; exits 1 if a target fails.
# Environment: BUILD (build folder), PYTHON (interpreter with pandas).
set -u
BUILD=${BUILD:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
file=$BUILD/bench/csv_bench.csv
gen=$BUILD/bench/gen_csv
bench=$BUILD/bench/bench_csv

if [ ! -x "$gen" ] || [ ! -x "$bench" ]; then
    echo "bench_csv: $gen or $bench missing (run make bench)"
    exit 1
fi
if [ ! -f "$file" ]; then
    echo "bench_csv: generating $file (once)"
    "$gen" "$file.tmp" 2000000 && mv "$file.tmp" "$file" || exit 1
fi
cat "$file" >/dev/null # into the page cache, for both readers alike

pandas_time() {
    "$PYTHON" - "$file" <<'PY'
import resource, sys, time
import pandas
t = time.perf_counter()
df = pandas.read_csv(sys.argv[1])
dt = time.perf_counter() - t
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print("pandas: %.3f s, %d rows, %d columns, peak RSS %.1f MB (pandas %s)"
      % (dt, df.shape[0], df.shape[1], rss, pandas.__version__))
PY
}

have_pandas=0
"$PYTHON" -c 'import pandas' 2>/dev/null && have_pandas=1
best_c=""
best_p=""
mem=""
for round in 1 2; do
    out=$("$bench" "$file") || { echo "FAIL: ingest_read_csv failed"; exit 1; }
    echo "$out"
    t=$(echo "$out" | sed -n 's/^csv: \([0-9.]*\) s.*/\1/p')
    mem=$(echo "$out" | sed -n 's/.*RSS\/decoded \([0-9.]*\).*/\1/p')
    best_c=$(awk -v a="$t" -v b="$best_c" 'BEGIN { print (b == "" || a < b) ? a : b }')
    if [ "$have_pandas" = 1 ]; then
        pout=$(pandas_time) || { echo "bench_csv: pandas failed"; have_pandas=0; continue; }
        echo "$pout"
        t=$(echo "$pout" | sed -n 's/^pandas: \([0-9.]*\) s.*/\1/p')
        best_p=$(awk -v a="$t" -v b="$best_p" 'BEGIN { print (b == "" || a < b) ? a : b }')
    fi
done

status=0
echo "csv best time: $best_c s"
if [ "$have_pandas" = 1 ] && [ -n "$best_p" ]; then
    ratio=$(awk -v c="$best_c" -v p="$best_p" 'BEGIN { printf "%.2f", p / c }')
    if awk -v r="$ratio" 'BEGIN { exit !(r >= 2.0) }'; then verdict=PASS; else verdict=FAIL; status=1; fi
    echo "$verdict: speed: pandas.read_csv $best_p s / ingest_read_csv $best_c s = ${ratio}x (target >= 2x)"
else
    echo "SKIP: speed ratio: pandas is not available to $PYTHON"
fi
if awk -v m="$mem" 'BEGIN { exit !(m <= 1.3) }'; then verdict=PASS; else verdict=FAIL; status=1; fi
echo "$verdict: memory: peak RSS / decoded doubles = $mem (target <= 1.3)"
exit $status

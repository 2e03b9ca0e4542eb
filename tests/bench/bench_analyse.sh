#!/bin/sh
# bench_analyse.sh - `shimmy analyse` on the bundled flight228 recording end
# to end (CSV ingest, axle motion, characteristics, energy judgement, the 11
# figures as PNG and SVG, report.pdf and report.html, characteristics.csv,
# motion.mat, summary.json): the median wall time of 3 runs.
# Environment: SHIMMY (binary), BUILD (build folder).
set -u
SHIMMY=${SHIMMY:-build/shimmy}
BUILD=${BUILD:-build}
out=$BUILD/bench/analyse_out
mkdir -p "$BUILD/bench"
cat testdata/flight228.csv >/dev/null # into the page cache
times=""
for run in 1 2 3; do
    t0=$(date +%s.%N)
    if ! "$SHIMMY" analyse testdata/flight228.csv --gear testdata/flight228.gear -o "$out" \
        --force >/dev/null; then
        echo "FAIL: shimmy analyse failed"
        exit 1
    fi
    t1=$(date +%s.%N)
    t=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
    echo "analyse flight228 run $run: $t s"
    times="$times $t"
done
median=$(echo "$times" | tr ' ' '\n' | grep . | sort -n | sed -n 2p)
nfig=$(ls "$out/figures" | grep -c '\.png$')
pages=$(pdfinfo "$out/report.pdf" 2>/dev/null | sed -n 's/^Pages: *//p')
echo "analyse flight228 (15 s at 1024 Hz, $nfig figures, ${pages:-?}-page PDF): median $median s of 3"

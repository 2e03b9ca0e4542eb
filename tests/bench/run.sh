#!/bin/sh
# run.sh - the benchmarks (make bench). Each bench_*.sh prints its figures.
set -u
status=0
for b in tests/bench/bench_*.sh; do
    [ -f "$b" ] || continue
    echo "== $b"
    sh "$b" || status=1
done
exit $status

#!/bin/sh
# bench_simulate.sh - 10 s of the twin-wheel gear with yaw free-play
# (models/table_3_1_freeplay.ini at V* = 100, settling on its limit cycle) at
# 2048 Hz output: target well under a second (PASS below 0.5 s).
# Environment: BUILD (build folder), RUNS.
set -u
BUILD=${BUILD:-build}
RUNS=${RUNS:-5}
line=$("$BUILD/bench/bench_simulate" models/table_3_1_freeplay.ini 100 "$RUNS") ||
    { echo "FAIL: bench_simulate did not run"; exit 1; }
s=$(echo "$line" | awk '{print $2}')
echo "twin-wheel gear with free-play ($(echo "$line" | awk '{print $12}') states), 10 s at 2048 Hz, median of $RUNS runs:"
echo "  shimmy simulation (GSL rk8pd + event location): $s s"
echo "  steps $(echo "$line" | awk '{print $4}'), free-play switches located $(echo "$line" | awk '{print $6}'), right-hand sides $(echo "$line" | awk '{print $8}')"
echo "  limit-cycle amplitude of the yaw element: $(echo "$line" | awk '{print $10}') deg"
awk -v s="$s" 'BEGIN { if (s < 0.5) { print "PASS"; exit 0 } print "FAIL"; exit 1 }'

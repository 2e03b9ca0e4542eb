#!/bin/sh
# bench_filtfilt.sh - zero-phase 4th-order Butterworth high-pass (0.5 Hz at
# 2048 Hz) of 8 channels x 2e6 samples: dsp_sosfiltfilt against
# scipy.signal.sosfiltfilt(sos, x, axis=-1) on the same array, one call for
# all channels, median of RUNS runs each. Target: at least 2x faster.
# Environment: BUILD (build folder), PYTHON (interpreter with SciPy), RUNS.
set -u
BUILD=${BUILD:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
RUNS=${RUNS:-5}
dir="$BUILD/bench"
in="$dir/filtfilt_in.f64"
out="$dir/filtfilt_out.f64"
trap 'rm -f "$in" "$out"' EXIT
c_line=$("$dir/bench_filtfilt" "$in" "$out" "$RUNS") || { echo "FAIL: bench_filtfilt did not run"; exit 1; }
c_s=$(echo "$c_line" | awk '{print $2}')
threads=$(echo "$c_line" | awk '{print $4}')
py_line=$("$PYTHON" - "$in" "$out" "$RUNS" <<'PY'
import sys, time
import numpy as np
from scipy import signal
x = np.fromfile(sys.argv[1], dtype="<f8").reshape(8, -1)
yc = np.fromfile(sys.argv[2], dtype="<f8").reshape(8, -1)
runs = int(sys.argv[3])
sos = signal.butter(4, 0.5, "highpass", fs=2048.0, output="sos")
times = []
for _ in range(runs):
    t0 = time.perf_counter()
    y = signal.sosfiltfilt(sos, x, axis=-1)
    times.append(time.perf_counter() - t0)
err = np.max(np.abs(yc - y)) / np.max(np.abs(y))
print("%.6f %.3e" % (sorted(times)[runs // 2], err))
PY
) || { echo "FAIL: SciPy run failed"; exit 1; }
py_s=$(echo "$py_line" | awk '{print $1}')
maxerr=$(echo "$py_line" | awk '{print $2}')
echo "sosfiltfilt 8 x 2e6, 4th-order high-pass, median of $RUNS runs:"
echo "  shimmy dsp_sosfiltfilt: $c_s s ($threads threads)"
echo "  scipy.signal.sosfiltfilt: $py_s s"
echo "  max |difference| / max |y|: $maxerr"
awk -v c="$c_s" -v p="$py_s" -v e="$maxerr" 'BEGIN {
    r = p / c
    printf "  speed-up: %.2fx (target >= 2x)\n", r
    if (r >= 2 && e <= 1e-9) { print "PASS"; exit 0 }
    print "FAIL"; exit 1
}'

#!/bin/sh
# bench_stability.sh - the gear-model stability analysis: a sweep of 1000
# speeds of the twin-wheel gear of table 3.1 with MAC tracking (target: well
# under 1 s) and a 101 x 101 stability map (target: a few seconds, < 5 s),
# with numpy.linalg.eigvals on the same 1000 system matrices side by side
# (the eigenvalues only; they must agree to 1e-9 relative).
# Environment: BUILD (build folder), PYTHON (interpreter with NumPy), RUNS.
set -u
BUILD=${BUILD:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
RUNS=${RUNS:-5}
dir="$BUILD/bench"
mat="$dir/stability_A.f64"
eig="$dir/stability_eig.f64"
trap 'rm -f "$mat" "$eig"' EXIT
line=$("$dir/bench_stability" models/table_3_1.ini "$mat" "$eig" "$RUNS") ||
    { echo "FAIL: bench_stability did not run"; exit 1; }
sweep_s=$(echo "$line" | awk '{print $2}')
map_s=$(echo "$line" | awk '{print $4}')
n=$(echo "$line" | awk '{print $6}')
py=$("$PYTHON" - "$mat" "$eig" "$n" "$RUNS" <<'PY'
import sys, time
import numpy as np
n = int(sys.argv[3]); runs = int(sys.argv[4])
A = np.fromfile(sys.argv[1], dtype="<f8").reshape(-1, n, n)
E = np.fromfile(sys.argv[2], dtype="<f8").reshape(-1, n, 2)
times = []
for _ in range(runs):
    t0 = time.perf_counter()
    w = [np.linalg.eigvals(a) for a in A]
    times.append(time.perf_counter() - t0)
err = 0.0
for wi, ei in zip(w, E):
    ws = sorted(wi, key=lambda z: (z.imag, z.real))
    ref = ei[:, 0] + 1j * ei[:, 1]
    err = max(err, max(abs(a - b) / max(abs(b), 1.0) for a, b in zip(ws, ref)))
print("%.6f %.3e" % (sorted(times)[runs // 2], err))
PY
) || { echo "FAIL: NumPy run failed"; exit 1; }
py_s=$(echo "$py" | awk '{print $1}')
maxerr=$(echo "$py" | awk '{print $2}')
echo "twin-wheel gear (table 3.1, $n states), median of $RUNS runs:"
echo "  shimmy sweep of 1000 speeds (ports + dgeev + MAC tracking): $sweep_s s"
echo "  numpy.linalg.eigvals on the same 1000 matrices (eigenvalues only): $py_s s"
echo "  max relative eigenvalue difference: $maxerr"
echo "  shimmy 101 x 101 stability map: $map_s s"
awk -v s="$sweep_s" -v m="$map_s" -v e="$maxerr" 'BEGIN {
    if (s < 0.5 && m < 5 && e <= 1e-9) { print "PASS"; exit 0 }
    print "FAIL"; exit 1
}'

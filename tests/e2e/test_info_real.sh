# test_info_real.sh - `shimmy info` on real files of others (tests/data):
# statistics checked against NumPy/SciPy reading the same files.
. tests/e2e/lib.sh

A=tests/data/csv/airbrakes_jackpot_launch_1.csv
expect_stdout "real CSV: a command channel stuck at its limits is flagged" \
    "^set_extension .*CLIPPED [0-9]+/[0-9]+@" info "$A"
expect_stdout "real CSV: an irregular logger clock is flagged" \
    "^time base 1: source timestamp_seconds, 6616 samples, .*\(JITTER\)" info "$A"

# Oracle: NumPy on the same file (tolerance 1e-12 relative: both read the
# same decimal text; the sums differ only in rounding).
run_shimmy info "$A" --json
if [ "$rc" -eq 0 ] && "$PYTHON" - "$E2E_TMP/out" "$A" <<'PY'
import json, sys
import numpy as np
d = json.load(open(sys.argv[1]))
a = np.genfromtxt(sys.argv[2], delimiter=",", names=True)
ch = {c["name"]: c for c in d["channels"]}
for name in ("raw_acceleration_x_gs", "pressure_pascals", "temperature_celsius"):
    x = a[name]
    x = x[np.isfinite(x)]
    c = ch[name]
    for key, want in (("min", x.min()), ("max", x.max()), ("mean", x.mean()),
                      ("rms", np.sqrt(np.mean(x * x)))):
        assert abs(c[key] - want) <= 1e-12 * max(abs(want), 1.0), (name, key, c[key], want)
    assert c["samples"] == len(a)
t = a["timestamp_seconds"]
med = np.median(np.diff(t))
assert abs(d["timebases"][0]["median_interval_s"] - med) < 1e-12
assert d["timebases"][0]["gaps"] == int(np.sum(np.diff(t) > 1.5 * med))
PY
then ok "real CSV: --json statistics match NumPy"; else
    fail "real CSV: --json statistics match NumPy (status $rc)"
fi

expect_error "real FDR export: a corrupt timestamp is an error" 1 \
    "spacelide_Flt9_aircraft_FDR1.csv: time 'Time' is not increasing at sample 467 \(from 0\): 48591.1 s after 619709391 s" \
    info tests/data/csv/spacelide_Flt9_aircraft_FDR1.csv

M=tests/data/mat/savemat_recording_v5.mat
run_shimmy info "$M" --json
if [ "$rc" -eq 0 ] && "$PYTHON" - "$E2E_TMP/out" "$M" <<'PY'
import json, sys
import numpy as np
import scipy.io
d = json.load(open(sys.argv[1]))
m = scipy.io.loadmat(sys.argv[2])
ch = {c["name"]: c for c in d["channels"]}
for name in ("ACC_JD_Y", "PSI", "COUNTS"):
    x = m[name].astype(float).ravel()
    c = ch[name]
    for key, want in (("min", x.min()), ("max", x.max()), ("mean", x.mean()),
                      ("rms", np.sqrt(np.mean(x * x)))):
        assert abs(c[key] - want) <= 1e-12 * max(abs(want), 1.0), (name, key, c[key], want)
assert d["format"] == "mat-v5" and abs(d["timebases"][0]["rate_hz"] - 512) < 1e-9
PY
then ok "real MAT: --json statistics match scipy.io.loadmat"; else
    fail "real MAT: --json statistics match scipy.io.loadmat (status $rc)"
fi

G="$E2E_TMP/one.gear"
printf '[recording]\ntime = time\n[channel ACC_JD_Y]\nrole = acceleration\nposition = 0.2 0 0.35\naxis = -y\n' > "$G"
expect_error "real MAT: one lateral accelerometer cannot give yaw" 1 \
    "one.gear: accelerometer layout \(ACC_JD_Y \(line 3\)\): yaw is not observable" \
    info "$M" --gear "$G"
printf '[channel COUNTS]\nrole = strut_pressure\n' > "$G"
expect_error "real MAT: a dimensionless unit does not fit a pressure" 1 \
    "one.gear:1: \[channel COUNTS\] \(unit from the recording\): unit '1' does not fit role strut_pressure" \
    info "$M" --gear "$G"
e2e_finish

# test_motion.sh - `shimmy motion`: usage errors, input errors, and the motion
# of simulated recordings (CSV and MAT in, CSV and MAT out) against their
# truth files: eta and xi of y_c over psi on the event's interior, from the
# reliable samples, within 2 % and 1 deg.
. tests/e2e/lib.sh

expect_stdout "motion --help describes --highpass" "--highpass HZ" motion --help
expect_stdout "motion -h documents the valid bits" "16 reliable" motion -h
expect_error "motion without a recording" 2 "shimmy motion: expected one RECORDING" motion
expect_error "motion without --gear" 2 "--gear GEAR is required" motion r.csv -o m.csv
expect_error "motion without -o" 2 "expected -o MOTION.csv\|.mat" motion r.csv --gear g.gear
expect_error "motion -o with another extension" 2 "expected a file name ending in .csv or .mat" \
    motion r.csv --gear g.gear -o m.txt
expect_error "motion --highpass not a number" 2 "--highpass: 'abc' is not a number" \
    motion r.csv --gear g.gear -o m.csv --highpass abc
expect_error "motion --highpass negative" 2 "--highpass: -1 Hz: must be > 0" \
    motion r.csv --gear g.gear -o m.csv --highpass -1
expect_error "motion --gear twice" 2 "--gear given twice" \
    motion r.csv --gear g.gear --gear h.gear -o m.csv
expect_error "motion with two recordings" 2 "got 'a.csv' and 'b.csv'" \
    motion a.csv b.csv --gear g.gear -o m.csv
expect_error "motion with an unknown option" 2 "unknown option '--fast'" \
    motion r.csv --gear g.gear -o m.csv --fast
expect_error "motion: missing gear file" 1 "^shimmy: no/such.gear: cannot open" \
    motion r.csv --gear no/such.gear -o m.csv

T=$E2E_TMP
"$SHIMMY" simulate flight228 -o "$T/f228.csv" --seed 2 2>/dev/null
"$SHIMMY" simulate roll -o "$T/roll.mat" 2>/dev/null
"$SHIMMY" simulate shimmy -o "$T/shimmy.csv" --seed 4 2>/dev/null
# who names the file: a fault of the recording's data names the recording
# (the library says it; the command adds nothing)
head -n 500 "$T/f228.csv" >"$T/short.csv"
expect_error "motion: a too short recording is named first" 1 \
    "^shimmy: [^ ]*short.csv: motion: the record is too short" \
    motion "$T/short.csv" --gear "$T/f228.gear" -o "$T/m.csv"
expect_error "motion: missing recording" 1 "no/such.csv" \
    motion no/such.csv --gear "$T/f228.gear" -o "$T/m.csv"

# check_truth NAME MOTION TRUTH: eta and xi of the motion file against the truth.
check_truth() {
    if "$PYTHON" - "$2" "$3" >"$T/check" 2>&1 <<'PY'
import json, sys
import numpy as np, scipy.io, scipy.signal
path, truth = sys.argv[1], json.load(open(sys.argv[2]))
if path.endswith('.mat'):
    m = scipy.io.loadmat(path)
    col = lambda k: m[k].ravel().astype(float)
else:
    import pandas as pd
    d = pd.read_csv(path, comment='#')
    col = lambda k: d[k].to_numpy(float)
t, yc, psi, valid = col('time_s'), col('y_c_m'), np.radians(col('psi_deg')), col('valid').astype(int)
ev = truth['event']
a, b = ev['interior_start_s'], ev['interior_end_s']
rel = (valid & 16) != 0
# Analytic signal of psi over its reliable stretch around the interior.
s = rel & (t > a - 0.5) & (t < b + 0.3)
i = np.flatnonzero(s)
brk = np.flatnonzero(np.diff(i) > 1)   # first contiguous stretch only
i = i[:brk[0] + 1] if len(brk) else i
h = np.imag(scipy.signal.hilbert(psi[i]))
sel = (t[i] >= a) & (t[i] <= b)
A = np.column_stack([psi[i][sel], h[sel]])
(ca, cb), *_ = np.linalg.lstsq(A, yc[i][sel], rcond=None)
# y_c = eta (cos xi psi - sin xi H(psi))
eta, xi = np.hypot(ca, cb), np.degrees(np.arctan2(-cb, ca)) % 360
de, dx = eta / ev['eta_m'] - 1, (xi - ev['xi_deg'] + 180) % 360 - 180
print(f"eta {eta:.4f} m (truth {ev['eta_m']:.4f}, {100*de:+.2f} %), xi {xi:.2f} deg "
      f"(truth {ev['xi_deg']:.2f}, {dx:+.2f}), {sel.sum()} reliable samples")
sys.exit(0 if abs(de) < 0.02 and abs(dx) < 1.0 and sel.sum() > 0.9 * (b - a) * 1024 else 1)
PY
    then ok "$1: $(cat "$T/check")"; else fail "$1"; sed 's/^/    /' "$T/check"; fi
}

expect_status "motion flight228 CSV -> CSV" 0 \
    motion "$T/f228.csv" --gear "$T/f228.gear" -o "$T/f228_motion.csv"
check_truth "flight228 motion matches the truth" "$T/f228_motion.csv" "$T/f228.truth.json"
if grep -q '^# highpass_hz: 2.5$' "$T/f228_motion.csv" &&
   grep -q '^# note: ACC_JD_Y: .* clipped' "$T/f228_motion.csv" &&
   grep -q '^time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,strut_deflection_m,wheel_1_hz,wheel_2_hz,valid$' \
       "$T/f228_motion.csv"; then
    ok "motion CSV: settings and notes in '#' lines, then the header"
else fail "motion CSV: settings and notes in '#' lines, then the header"; fi
expect_stdout "the motion CSV reads as a recording (info)" "^psi_deg .* 15361" \
    info "$T/f228_motion.csv"

expect_status "motion roll MAT -> MAT" 0 \
    motion "$T/roll.mat" --gear "$T/roll.gear" -o "$T/roll_motion.mat"
check_truth "roll motion (MAT) matches the truth" "$T/roll_motion.mat" "$T/roll.truth.json"
if "$PYTHON" -c "
import scipy.io, numpy as np, sys
m = scipy.io.loadmat(sys.argv[1])
s = m['settings'][0, 0]
ok = s['roll_observable'][0, 0] == 1 and np.isfinite(m['phi_deg']).mean() > 0.9
sys.exit(0 if ok else 1)" "$T/roll_motion.mat"; then
    ok "motion MAT: settings struct, roll observable, phi measured"
else fail "motion MAT: settings struct, roll observable, phi measured"; fi

expect_status "motion shimmy --highpass 3 to stdout" 0 \
    motion "$T/shimmy.csv" --gear "$T/shimmy.gear" -o - --highpass 3
cp "$E2E_TMP/out" "$T/shimmy_motion.csv"
if grep -q '^# highpass_hz: 3$' "$T/shimmy_motion.csv"; then ok "--highpass is recorded"
else fail "--highpass is recorded"; fi
check_truth "shimmy motion (--highpass 3) matches the truth" "$T/shimmy_motion.csv" \
    "$T/shimmy.truth.json"

# A gear file without the wheel-centre accelerometers cannot observe yaw.
sed -e '/^\[channel ACC_W[IO]_X\]/,/^$/d' "$T/f228.gear" > "$T/noyaw.gear"
expect_error "motion: layout without yaw is refused" 1 \
    "^shimmy: .*noyaw.gear: accelerometer layout .*yaw is not observable" \
    motion "$T/f228.csv" --gear "$T/noyaw.gear" -o "$T/m.csv"
[ ! -e "$T/m.csv" ] && ok "no motion file after an error" || fail "no motion file after an error"
expect_error "motion: high-pass above Nyquist" 1 "must be below half the rate" \
    motion "$T/f228.csv" --gear "$T/f228.gear" -o "$T/m.csv" --highpass 600
e2e_finish

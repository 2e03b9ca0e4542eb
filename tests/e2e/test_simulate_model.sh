#!/bin/sh
# test_simulate_model.sh - `shimmy simulate --model` end to end: identify on a
# simulated recording (road-level channels, and synthesised accelerometers)
# against the eigen-analysis of `shimmy stability`; the limit cycle of the
# twin-wheel gear with free-play against `shimmy stability --amplitude`;
# determinism; MAT output; the scenario form still works; bad input.
. "$(dirname "$0")/lib.sh"
T=$E2E_TMP
M=models/table_3_1.ini

# compare_summary NAME SUMMARY.json MODES.csv: the event's f, damping, eta, xi
# against mode 1 (the unstable one) within the characteristics tests'
# tolerances (f 1 %, eta 5 %, xi 3 deg, growth 25 %), and the verdict shimmy
compare_summary() {
    if "$PYTHON" - "$2" "$3" <<'EOF'
import csv, json, sys
s = json.load(open(sys.argv[1]))
m = next(r for r in csv.DictReader(open(sys.argv[2])) if r["mode"] == "1")
e = s["events"][0]
f, re, eta, xi = (float(m[k]) for k in ("freq_hz", "real_per_s", "eta_m", "xi_deg"))
bad = []
if abs(e["f_hz"] / f - 1) > 0.01: bad.append("f %g vs %g" % (e["f_hz"], f))
if abs(e["growth_per_s"] / re - 1) > 0.25: bad.append("growth %g vs %g" % (e["growth_per_s"], re))
if abs(e["eta_m"] / eta - 1) > 0.05: bad.append("eta %g vs %g" % (e["eta_m"], eta))
if abs((e["xi_deg"] - xi + 180) % 360 - 180) > 3: bad.append("xi %g vs %g" % (e["xi_deg"], xi))
if s["verdict"] != "shimmy": bad.append("verdict " + s["verdict"])
print("    f %.4f/%.4f Hz, growth %.4f/%.4f 1/s, eta %.4f/%.4f m, xi %.2f/%.2f deg, %s"
      % (e["f_hz"], f, e["growth_per_s"], re, e["eta_m"], eta, e["xi_deg"], xi, s["verdict"]))
if bad:
    print("    " + "; ".join(bad))
    sys.exit(1)
EOF
    then ok "$1"; else fail "$1"; fi
}

# --- identify on the simulation: road level ----------------------------------------
run_shimmy stability "$M" --speed 180 -o "$T/modes.csv"
run_shimmy simulate --model "$M" --speed 180 --duration 4 -o "$T/road.csv" --gear-out "$T/road.gear"
[ "$rc" -eq 0 ] && ok "simulate --model writes the recording and its gear file" ||
    { fail "simulate --model (status $rc)"; sed 's/^/    /' "$T/err" | head -3; }
run_shimmy identify "$T/road.csv" --gear "$T/road.gear" -o "$T/road_char.csv" --json "$T/road.json"
[ "$rc" -eq 0 ] && compare_summary "identify on road-level y_c and psi recovers mode 1" \
    "$T/road.json" "$T/modes.csv" || fail "identify on the road-level recording (status $rc)"

# --- identify on synthesised accelerometers (roll observable) -------------------------
cat >"$T/sensors.gear" <<'EOF'
[recording]
time = time
[channel JD_X]
role = acceleration
position = 0.2 0 0.35
axis = x
[channel JD_Y]
role = acceleration
position = 0.2 0 0.35
axis = y
[channel WI_X]
role = acceleration
position = 0 0.38 0
axis = x
[channel WO_X]
role = acceleration
position = 0 -0.38 0
axis = x
[channel WI_Z]
role = acceleration
position = 0 0.38 0
axis = z
[channel WO_Z]
role = acceleration
position = 0 -0.38 0
axis = z
[channel AX_Y]
role = acceleration
position = 0 0 0
axis = y
EOF
run_shimmy simulate --model "$M" --speed 180 --duration 5 --disturbance pulse=0.5,500 \
    --sensors "$T/sensors.gear" -o "$T/acc.mat" --gear-out "$T/acc.gear"
[ "$rc" -eq 0 ] && ok "simulate --sensors writes accelerometers (MAT)" || fail "simulate --sensors (status $rc)"
if grep -q "role = acceleration" "$T/acc.gear" && ! grep -q "channel y_c" "$T/acc.gear"; then
    ok "gear-out describes the accelerometers"; else fail "gear-out describes the accelerometers"; fi
run_shimmy identify "$T/acc.mat" --gear "$T/acc.gear" -o "$T/acc_char.csv" --json "$T/acc.json"
[ "$rc" -eq 0 ] && compare_summary "identify on synthesised accelerometers recovers mode 1" \
    "$T/acc.json" "$T/modes.csv" || fail "identify on the accelerometers (status $rc)"

# compare: the accelerometer simulation as "measured" against the same run's
# road-level channels as "simulated" (each with its gear file): no difference
run_shimmy simulate --model "$M" --speed 180 --duration 5 --disturbance pulse=0.5,500 \
    -o "$T/roadp.csv" --gear-out "$T/roadp.gear"
run_shimmy compare "$T/acc.mat" "$T/roadp.csv" --gear "$T/acc.gear" --sim-gear "$T/roadp.gear" \
    -o "$T/cmp"
if [ "$rc" -eq 0 ] && grep -Eq "df [+-]0\.0[0-9] %, dlambda [+-]0\.[0-9]+ %, deta [+-][0-4]\.[0-9]+ %, dxi [+-][0-2]\.[0-9] deg" "$T/out"; then
    ok "compare reads the simulation (accelerometers against road level)"; else
    fail "compare of two simulations (status $rc)"; sed 's/^/    /' "$T/out" "$T/err" | head -5; fi

# --- limit cycle of the twin-wheel gear with free-play --------------------------------
F=models/table_3_1_freeplay.ini
run_shimmy stability "$F" --speed 100 --amplitude 0.05:20:100 -o "$T/amp.csv"
pred=$(sed -n 's/^limit cycle: amplitude \([0-9.e+-]*\) deg.*/\1/p' "$T/out")
run_shimmy simulate --model "$F" --speed 100 --duration 10 --disturbance yaw=1 -o "$T/fp.csv"
if [ -n "$pred" ] && "$PYTHON" - "$T/fp.csv" "$pred" <<'EOF'
import sys, numpy as np, pandas as pd
d = pd.read_csv(sys.argv[1])["yaw_element_angle [rad]"].to_numpy()
sim = np.degrees(np.abs(d[-2048:]).max()); pred = float(sys.argv[2])
print("    limit cycle: simulated %.4f deg, harmonic balance %.4f deg (%+.2f %%)"
      % (sim, pred, 100 * (sim / pred - 1)))
sys.exit(0 if abs(sim / pred - 1) < 0.15 else 1)
EOF
then ok "free-play limit cycle within 15 % of stability --amplitude"; else
    fail "free-play limit cycle (prediction '$pred')"; fi
# the non-linear damper (section 5.6): the harmonic balance predicts the
# fundamental, so the simulation's fundamental over its last 2 s is compared
D=models/table_3_1_damper.ini
run_shimmy stability "$D" --speed 200 --amplitude 0.01:5:200 -o "$T/ampd.csv"
pred=$(sed -n 's/^limit cycle: amplitude \([0-9.e+-]*\) deg.*/\1/p' "$T/out")
fpred=$(sed -n 's/^limit cycle: .* deg of .*, \([0-9.]*\) Hz.*/\1/p' "$T/out")
run_shimmy simulate --model "$D" --speed 200 --duration 10 -o "$T/dm.csv"
run_shimmy stability "$D" --speed 200 --amplitude 0.01:5:50 -o "$T/fig527.svg"
if [ "$rc" -eq 0 ] && grep -q "<svg" "$T/fig527.svg" && grep -q "unstable limit cycle (threshold)" "$T/out"; then
    ok "stability --amplitude draws figure 5.27 and names both limit cycles"; else
    fail "stability --amplitude figure (status $rc)"; fi
if [ -n "$pred" ] && "$PYTHON" - "$T/dm.csv" "$pred" "$fpred" <<'EOF'
import sys, numpy as np, pandas as pd
r = pd.read_csv(sys.argv[1]).iloc[-4096:]
t, x = r["time [s]"].to_numpy(), r["damper_angle [rad]"].to_numpy()
pred, fpred = float(sys.argv[2]), float(sys.argv[3])
best = None
for f in np.linspace(0.9 * fpred, 1.1 * fpred, 2001):
    A = np.c_[np.cos(2 * np.pi * f * t), np.sin(2 * np.pi * f * t), np.ones_like(t)]
    c = np.linalg.lstsq(A, x, rcond=None)[0]
    res = np.sum((A @ c - x) ** 2)
    if best is None or res < best[0]:
        best = (res, f, np.degrees(np.hypot(c[0], c[1])))
print("    damper limit cycle: fundamental %.4f deg at %.3f Hz (peak %.4f deg), harmonic "
      "balance %.4f deg at %.3f Hz (%+.2f %%)" % (best[2], best[1],
      np.degrees(np.abs(x).max()), pred, fpred, 100 * (best[2] / pred - 1)))
sys.exit(0 if abs(best[2] / pred - 1) < 0.15 and abs(best[1] / fpred - 1) < 0.02 else 1)
EOF
then ok "non-linear damper limit cycle within 15 % of stability --amplitude"; else
    fail "non-linear damper limit cycle (prediction '$pred')"; fi
run_shimmy simulate --model "$F" --speed 100 --duration 3 --linear --disturbance yaw=1 -o "$T/lin.csv"
if [ "$rc" -eq 0 ] && "$PYTHON" -c "
import sys, numpy as np, pandas as pd
d = pd.read_csv('$T/lin.csv')['psi [rad]'].to_numpy()
sys.exit(0 if np.abs(d[-1024:]).max() < 0.05 * np.abs(d[:1024]).max() else 1)"; then
    ok "--linear: the same gear below its threshold decays"; else fail "--linear decays"; fi

# --- determinism, formats -------------------------------------------------------------
run_shimmy simulate --model "$F" --speed 100 --duration 1 -o "$T/d1.csv"
run_shimmy simulate --model "$F" --speed 100 --duration 1 -o "$T/d2.csv"
cmp -s "$T/d1.csv" "$T/d2.csv" && ok "same inputs, same bytes (CSV)" || fail "CSV differs between runs"
run_shimmy simulate --model "$F" --speed 100 --duration 1 -o "$T/d1.mat" --format v73
run_shimmy simulate --model "$F" --speed 100 --duration 1 -o "$T/d2.mat" --format v73
if "$PYTHON" -c "
import sys, h5py, numpy as np
a, b = h5py.File('$T/d1.mat', 'r'), h5py.File('$T/d2.mat', 'r')
ks = [k for k in a.keys() if isinstance(a[k], h5py.Dataset) and a[k].dtype.kind == 'f']
sys.exit(0 if ks and all(np.array_equal(a[k][()], b[k][()]) for k in ks) else 1)"; then
    ok "same inputs, same values (MAT v7.3)"; else fail "MAT values differ between runs"; fi
expect_stdout "info reads the simulated MAT file" "psi" info "$T/d1.mat"
expect_status "the scenario form still works" 0 simulate damped -o "$T/damped.csv"

# --- bad input ------------------------------------------------------------------------
sed 's/^\[freeplay\].*/[nonlinear_damper]\ncentre_stiffness = 10\noff_centre_stiffness = 1\nquadratic_damping = 1/; /^half_gap/d' \
    "$F" >"$T/missing.ini"
expect_error "element section with a missing key" 1 "missing.ini:[0-9]+: \[nonlinear_damper\]: missing key 'preload'" \
    simulate --model "$T/missing.ini" --speed 100 --duration 1 -o "$T/x.csv"
expect_error "negative free-play" 1 "half_gap must be > 0 \(got -0.1 deg\)" \
    simulate --model "$F" --set freeplay.half_gap=-0.1 --speed 100 --duration 1 -o "$T/x.csv"
expect_error "a duration beyond the memory limit" 1 "more than the memory limit" \
    simulate --model "$F" --speed 100 --duration 1e7 -o "$T/x.csv"
expect_error "a deceleration that stops the gear" 1 "the gear stops at t = 5 s" \
    simulate --model "$F" --speed 100 --decel 20 --duration 6 -o "$T/x.csv"
expect_error "no speed" 2 "expected --speed" simulate --model "$F" --duration 1 -o "$T/x.csv"
expect_error "bad disturbance" 2 "--disturbance: 'roll=3'" \
    simulate --model "$F" --speed 100 --duration 1 --disturbance roll=3 -o "$T/x.csv"
expect_error "--amplitude without an element" 1 "needs a non-linear element" \
    stability "$M" --speed 100 --amplitude 0.1:1:5 -o "$T/x.csv"
expect_error "--amplitude range" 2 "expected A0:A1:N" \
    stability "$F" --speed 100 --amplitude 1:0.1:5 -o "$T/x.csv"
[ ! -e "$T/x.csv" ] && ok "no output after an error" || fail "an output was left after an error"
e2e_finish

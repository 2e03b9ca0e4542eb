# test_info_csv.sh - `shimmy info` on real CSV files: the channel table, the
# JSON form, the gear-file checks against the recording.
. tests/e2e/lib.sh

# A 4 s recording at 1000 Hz of the thesis layout (section 6.1): jacking-dome
# x/y accelerometers at (0.3, 0, 0.8) m, wheel-centre x accelerometers at
# y = +-0.4 m; 12.5 Hz yaw oscillation. DOME_Y is clipped at +-1.5 g, OMEGA
# has one empty cell, and the time column has one 10 ms gap after t = 2.999 s.
R="$E2E_TMP/rec.csv"
awk 'BEGIN {
    pi = 3.14159265358979; w = 2 * pi * 12.5;
    print "time [s],DOME_X [g],DOME_Y [g],WHL_IN [g],WHL_OUT [g],OMEGA [rpm],VGND [kt],AUX";
    for (i = 0; i < 4000; i++) {
        t = i / 1000.0; tt = t + (i >= 3000 ? 0.01 : 0);
        yaw = -w * w * 0.01 * sin(w * t);
        ay = -w * w * 0.005 * sin(w * t + 3.84);
        dy = (ay + 0.3 * yaw) / 9.80665; if (dy > 1.5) dy = 1.5; if (dy < -1.5) dy = -1.5;
        om = (i == 100) ? "" : sprintf("%.9g", 1200 + 10 * sin(t));
        printf "%.9g,%.9g,%.9g,%.9g,%.9g,%s,%.9g,%.9g\n", tt, 0.001 * sin(2 * pi * 3 * t),
            dy, -0.4 * yaw / 9.80665, 0.4 * yaw / 9.80665, om, 120, i % 7;
    }
}' > "$R"

G="$E2E_TMP/rec.gear"
cat > "$G" <<'GEAR'
[recording]
time = time
[tyre]
half_contact_length = 0.085
relaxation_length = 3a
[channel DOME_X]
role = acceleration
position = 0.3 0 0.8
axis = x
[channel DOME_Y]
role = acceleration
position = 0.3 0 0.8
axis = y
[channel WHL_IN]
role = acceleration
position = 0 0.4 0
axis = x
[channel WHL_OUT]          # outboard wheel centre
role = acceleration
position = 0 -0.4 0
axis = x
[channel OMEGA]
role = wheel_speed
[channel VGND]
role = ground_speed
GEAR

# the 10 ms gap: 10 missing rows inserted as NaN (4000 read, 4010 on the grid)
expect_stdout "info lists every channel" "^WHL_OUT +g +4010 " info "$R"
expect_stdout "info flags the clipped channel" "^DOME_Y .*CLIPPED [0-9]+/[0-9]+@" info "$R"
expect_stdout "info counts the empty cell and the inserted rows" "^OMEGA +rpm +4010 .* 11  " info "$R"
expect_stdout "info flags the time gap" "^DOME_X .*GAPS 1@2\.999" info "$R"
expect_stdout "info describes the time base" "^time base 1: source time, 4010 samples, t0 0 s, rate 1000 Hz, uniform; first gap at 2.999 s, largest 0.011 s; rate and start fitted to the times: resolution 0.001 s" info "$R"
# DOME_Y, the only lateral sensor, clips most of the time: identify would
# refuse the recording, so info --gear shows everything, then says so and
# exits 1 ("validation: ok" means the analysis runs).
expect_stdout_rc() { # NAME STATUS REGEX ARGS...
    name=$1; want=$2; regex=$3; shift 3
    run_shimmy "$@"
    if [ "$rc" -eq "$want" ] && grep -Eq -- "$regex" "$E2E_TMP/out"; then ok "$name"; else
        fail "$name (status $rc, expected $want and stdout matching '$regex')"
        sed 's/^/    /' "$E2E_TMP/err" | head -5
    fi
}
expect_stdout_rc "--gear shows conversion to SI" 1 "^DOME_Y +acceleration +g -> m/s\^2 " \
    info "$R" --gear "$G"
expect_stdout_rc "--gear runs the identification as a check" 1 \
    "^identification: REFUSED with the default settings: .*rec\.csv: motion: no valid stretch of at least 1 s where both lateral translation and yaw are observed" \
    info "$R" --gear "$G"
expect_stdout_rc "--gear validation fails when identify would refuse" 1 \
    "^validation: FAILED \(identify and motion would refuse this recording with this gear file" \
    info "$R" --gear "$G"
expect_stdout_rc "--gear shows the layout" 1 \
    "accelerometer layout: 4 sensors; solved a_x, a_y, pitch, yaw; assumed zero: a_z, roll \(so y_c = y_axle\); condition number" \
    info "$R" --gear "$G"

run_shimmy info "$R" --gear "$G" --json
if [ "$rc" -eq 1 ] && "$PYTHON" - "$E2E_TMP/out" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
ch = {c["name"]: c for c in d["channels"]}
assert ch["DOME_Y"]["clipping"]["suspected"] and ch["DOME_Y"]["clipping"]["runs"] >= 10
assert abs(ch["DOME_Y"]["max"] - 1.5 * 9.80665) < 1e-9, ch["DOME_Y"]["max"]
assert ch["DOME_Y"]["unit"] == "m/s^2" and ch["DOME_Y"]["unit_file"] == "g"
assert not ch["DOME_X"]["clipping"]["suspected"]
assert ch["OMEGA"]["nan_count"] == 11 and ch["OMEGA"]["unit"] == "rad/s"
assert abs(ch["OMEGA"]["mean"] - 1200 * 2 * math.pi / 60) < 1.0
assert abs(ch["VGND"]["min"] - 120 * 1852 / 3600) < 1e-9
assert ch["AUX"]["converted"] is False and ch["AUX"]["role"] is None
assert ch["WHL_IN"]["samples"] == 4010 and abs(ch["WHL_IN"]["rate_hz"] - 1000) < 1e-6
assert ch["WHL_IN"]["time_gaps"] is True
tb = d["timebases"][0]
assert tb["gaps"] == 1 and abs(tb["largest_gap_s"] - 0.011) < 1e-9
assert tb["inserted_rows"] == 10 and tb["fitted"] and tb["uniform"]
lay = d["gear"]["layouts"][0]
assert lay["solved"] == ["a_x", "a_y", "pitch", "yaw"], lay["solved"]
assert lay["assumed_zero"] == ["a_z", "roll"]
# yaw row of the solve matrix: (outboard - inboard) / (2 * 0.4)
yaw = lay["solve_matrix"][3]
assert abs(yaw[2] + 1.25) < 1e-9 and abs(yaw[3] - 1.25) < 1e-9, yaw
assert abs(d["gear"]["relaxation_length_m"] - 0.255) < 1e-12
assert d["gear"]["identification"]["runs"] is False and not d["gear"]["valid"]
PY
then ok "--json carries stats, clipping, conversion and layout"; else
    fail "--json carries stats, clipping, conversion and layout (status $rc)"
fi

B="$E2E_TMP/bad.gear"
sed 's/^\[channel WHL_OUT\]/[channel WHL_0UT]/' "$G" > "$B"
expect_error "a gear channel missing from the recording" 1 \
    "bad.gear:18: channel 'WHL_0UT' is not in .*rec.csv \(closest match: 'WHL_OUT'; available: .*DOME_X, DOME_Y" \
    info "$R" --gear "$B"
sed 's/^time = time/time = TIME/' "$G" > "$B"
expect_error "the time channel missing" 1 \
    "rec.csv: no column 'TIME' for the time; the columns are: time, DOME_X" \
    info "$R" --gear "$B"
sed '/^\[channel WHL_IN\]/,/^axis/d' "$G" | sed '/^\[channel WHL_OUT\]/,/^axis/d' > "$B"
expect_error "a layout without yaw is refused" 1 \
    "bad.gear: accelerometer layout \(DOME_X \(line 6\), DOME_Y \(line 10\)\): yaw is not observable: needs two longitudinal accelerometers at different lateral positions" \
    info "$R" --gear "$B"
sed 's/^role = ground_speed/role = strut_pressure/' "$G" > "$B"
expect_error "a unit that does not fit the role" 1 \
    "bad.gear:24: \[channel VGND\] \(unit from the recording\): unit 'kt' does not fit role strut_pressure: it cannot be converted to Pa" \
    info "$R" --gear "$B"
printf '[channel AUX]\nrole = displacement\nposition = 0 0 0\naxis = y\n' > "$B"
expect_error "a channel without a unit" 1 \
    "bad.gear:1: \[channel AUX\] \(displacement\) has no unit in .*rec.csv: add 'unit = ...' to its section" \
    info "$R" --gear "$B"

T="$E2E_TMP/back.csv"
printf 'time [s],A [m]\n0,1\n0.001,2\n0.0005,3\n0.003,4\n' > "$T"
expect_error "time going backwards is an error" 1 \
    "back.csv: time 'time' is not increasing at sample 2 \(from 0\): 0.0005 s after 0.001 s" info "$T"
e2e_finish

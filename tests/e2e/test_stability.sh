#!/bin/sh
# End-to-end tests of `shimmy stability` on the bundled models.
. tests/e2e/lib.sh
T=$E2E_TMP

expect_stdout "stability: table 3.1 threshold V* = 149.28" \
    '^threshold: unstable from V = 149\.28' stability models/table_3_1.ini --sweep 50:250:21 -o "$T/s.csv"
if head -1 "$T/s.csv" | grep -qx 'speed_mps,mode,real_per_s,imag_rad_per_s,freq_hz,damping_ratio,eta_m,xi_deg,wavelength_m' &&
   [ "$(wc -l <"$T/s.csv")" -eq $((21 * 4 + 1)) ]; then ok "stability: sweep CSV columns and rows"
else fail "stability: sweep CSV columns and rows"; fi
# mode 1 keeps its number through the crossing near V* = 200: unstable at 200
if awk -F, '$1 == 200 && $2 == 1 { exit !($3 > 0 && $5 > 17.8 && $5 < 17.9) }' "$T/s.csv"
then ok "stability: tracked mode 1 is the unstable 17.8 Hz mode at V* = 200"
else fail "stability: tracked mode 1 is the unstable 17.8 Hz mode at V* = 200"; fi

# table 2.1, last row, through the command line
run_shimmy stability models/trailing_wheel_baseline.ini --speed 150 --set tyre.cornering_stiffness=22 -o -
if [ "$rc" -eq 0 ] && awk -F, 'NR == 2 { f = sprintf("%.2f", $5); d = sprintf("%.2f", 100 * $6) }
        END { exit !(f == "17.87" && d == "-0.58") }' "$T/out"
then ok "stability: table 2.1 C_fa* = 22 mode 1 17.87 Hz (-0.58 %)"
else fail "stability: table 2.1 C_fa* = 22 mode 1 17.87 Hz (-0.58 %)"; fi

for ext in svg png pdf; do
    expect_status "stability: speed figure .$ext" 0 stability models/table_3_1.ini --sweep 50:200:16 -o "$T/f.$ext"
    [ -s "$T/f.$ext" ] || fail "stability: speed figure .$ext is empty"
done
if head -c 4 "$T/f.pdf" | grep -q '%PDF'; then ok "stability: PDF"; else fail "stability: PDF"; fi
expect_status "stability: modes figure" 0 stability models/table_3_1.ini --sweep 50:200:4 --plot modes -o "$T/m.svg"
expect_stdout "stability: Nyquist margins at V* = 200 (gain margin < 0)" \
    'gain margin -[0-9.]+ dB' stability models/table_3_1.ini --speed 200 --plot nyquist -o "$T/n.svg"
expect_status "stability: Nyquist CSV" 0 stability models/config_1.ini --speed 100 --plot nyquist -o "$T/n.csv"
head -1 "$T/n.csv" | grep -qx 'f_hz,re,im,magnitude,phase_deg' && ok "stability: Nyquist CSV columns" ||
    fail "stability: Nyquist CSV columns"
expect_status "stability: map CSV" 0 stability models/trailing_wheel_baseline.ini --speed 150 \
    --map structure.mechanical_trail=-0.5:1:6 structure.yaw_stiffness=0:40:5 -o "$T/map.csv"
if head -1 "$T/map.csv" | grep -qx 'structure.mechanical_trail,structure.yaw_stiffness,max_real_per_s,least_damping_ratio' &&
   [ "$(wc -l <"$T/map.csv")" -eq 31 ]; then ok "stability: map CSV rows"; else fail "stability: map CSV rows"; fi
expect_status "stability: map figure" 0 stability models/table_3_1.ini --speed 200 \
    --map structure.mechanical_trail=-0.5:1:11 structure.yaw_stiffness=5:40:11 -o "$T/map.png"

# bad input
printf '[model]\ntype = trailing_wheel\n[structure]\nmass = 1\nyaw_inertia = 0.5\nmechanical_trail = 0.4\nyaw_stifness = 15\n' >"$T/bad.ini"
expect_error "stability: unknown key names file:line" 1 'bad\.ini:7: unknown key .yaw_stifness.' \
    stability "$T/bad.ini" --speed 100 -o "$T/x.csv"
expect_error "stability: --set error names --set" 1 '--set structure\.wheel_mass: .*must be >= 0' \
    stability models/table_3_1.ini --speed 100 --set structure.wheel_mass=-1 -o "$T/x.csv"
expect_error "stability: bad --sweep" 2 '--sweep' stability models/table_3_1.ini --sweep 100:50:3 -o "$T/x.csv"
expect_error "stability: --speed and --sweep" 2 'one of --speed and --sweep' stability models/table_3_1.ini -o "$T/x.csv"
expect_error "stability: bad --map key" 2 'not a numeric model key' stability models/table_3_1.ini --speed 100 \
    --map structure.trail=0:1:3 structure.yaw_stiffness=0:1:3 -o "$T/x.csv"
expect_error "stability: bad extension" 2 'expected .csv' stability models/table_3_1.ini --speed 100 -o "$T/x.txt"
expect_error "stability: missing file" 1 'cannot open' stability "$T/none.ini" --speed 100 -o "$T/x.csv"
[ -e "$T/x.csv" ] && fail "stability: no output after an error" || ok "stability: no output after an error"

# shimmy analyse --model: the model's modes at the main event's speed in the report
# (56.4 m/s since issue 13: flight228's one event spans the clipped stretch to 20 s,
# the aircraft decelerating; 57.2 m/s for the 15.4-17.9 s event before)
expect_stdout "analyse --model: the model's modes at the event's speed" \
    '^model mode 1 at 5[67]\.[0-9]+ m/s: f [0-9.]+ Hz' \
    analyse testdata/flight228.csv --gear testdata/flight228.gear --model models/table_3_1.ini -o "$T/an"
if grep -q 'Predicted against measured' "$T/an/report.html" &&
   grep -q 'model, mode 3' "$T/an/report.html" && [ -s "$T/an/figures/01_stability_event1.svg" ]
then ok "analyse --model: the table of the report"; else fail "analyse --model: the table of the report"; fi
expect_error "analyse --model: a bad model file fails before the analysis" 1 'bad\.ini:7: unknown key' \
    analyse testdata/flight228.csv --gear testdata/flight228.gear --model "$T/bad.ini" -o "$T/an2"
[ -e "$T/an2" ] && fail "analyse --model: no OUTDIR after the error" || ok "analyse --model: no OUTDIR after the error"
e2e_finish

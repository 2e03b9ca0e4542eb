# test_recording_parts.sh - one recording in several files (the gear file's
# [recording] files = ..., a channel's file = ...; tests/e2e/recording_parts.py
# lists the shapes): each gives the exact MAT file's verdict and f, eta, xi
# (0.05 %, 0.5 %, 0.3 deg) at 1000, 1024 and 2048 Hz; mismatched rates,
# overlapping or disordered parts, a missing channel, time ranges that do not
# overlap and a faster channel are refused with a message that says what
# differs. `info --gear` lists the files.
. tests/e2e/lib.sh

"$PYTHON" tests/e2e/recording_parts.py "$SHIMMY" "$E2E_TMP/parts" 1024 1000 2048 \
    > "$E2E_TMP/parts.log" 2>&1
cat "$E2E_TMP/parts.log"
grep -q '^\[  FAILED  \]' "$E2E_TMP/parts.log" && e2e_failures=$((e2e_failures + 1))
grep -q '^\[       OK \]' "$E2E_TMP/parts.log" || fail "recording_parts.py ran (see above)"

D="$E2E_TMP/parts"
expect_stdout "info --gear lists the parts of the recording" \
    "^  file 2: .*g2_1024\.csv \(csv, 14040 samples, 1024 Hz, 11\.29[0-9]* to 25 s\), after a gap of 297 missing rows" \
    info "$D/g1_1024.csv" --gear "$D/parts_gap_1024.gear"
expect_stdout "info --gear lists a channel's file" \
    "^  file 2: .*slow_1024\.csv \(csv, 1089 samples, 64 Hz, 9 to 26 s\): channels GS, STRUT_DEFL, STRUT_P, linearly interpolated" \
    info "$D/main_1024.csv" --gear "$D/side_1024.gear"
expect_stdout "info --json lists the parts" '"rows_before": 297' \
    info "$D/g1_1024.csv" --gear "$D/parts_gap_1024.gear" --json
# info --gear runs the identification check with the analysis options given
expect_stdout "info --gear checks with the default settings" \
    "^identification: runs with the default settings \(1 event, verdict shimmy\)" \
    info "$D/p1_1024.csv" --gear "$D/parts_csv_1024.gear"
expect_stdout "info --gear checks with the analysis options given" \
    "^identification: runs with the analysis options given \(0 events, verdict none\)" \
    info "$D/p1_1024.csv" --gear "$D/parts_csv_1024.gear" --band 30,60 --highpass 10
expect_status "info: analysis options need --gear" 2 info "$D/p1_1024.csv" --highpass 2
# without RECORDING the parts of [recording] files = are the recording
expect_stdout "identify --gear without RECORDING reads the parts" "^verdict: shimmy" \
    identify --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/noarg.csv"
"$SHIMMY" identify "$D/p1_1024.csv" --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/named.csv" \
    >/dev/null 2>&1
if cmp -s "$E2E_TMP/noarg.csv" "$E2E_TMP/named.csv"; then
    ok "identify without RECORDING writes the characteristics of the named part's run"
else fail "identify without RECORDING writes the characteristics of the named part's run"; fi
expect_stdout "info --gear without RECORDING lists the parts" "^  file 2: .*p2_1024\.csv" \
    info --gear "$D/parts_csv_1024.gear"
expect_status "motion --gear without RECORDING" 0 \
    motion --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/noarg_m.csv"
"$SHIMMY" motion "$D/p2_1024.csv" --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/named_m.csv" \
    >/dev/null 2>&1
if cmp -s "$E2E_TMP/noarg_m.csv" "$E2E_TMP/named_m.csv"; then
    ok "motion without RECORDING writes the motion of the named part's run"
else fail "motion without RECORDING writes the motion of the named part's run"; fi
expect_stdout "analyse --gear without RECORDING" "^verdict: shimmy" \
    analyse --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/noarg_an"
expect_stdout "compare with one input: MEASURED is the parts" "^shift: [+-]0\.0000 s" \
    compare "$D/p1_1024.csv" --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/noarg_cmp"
for cmd in info motion analyse; do
    expect_error "$cmd: a RECORDING that is not one of the parts is a usage error" 2 \
        "RECORDING '.*main_1024\.csv' is not one of the parts of the recording that .*parts_csv_1024\.gear:[0-9]+ lists \(\[recording\] files = p1_1024\.csv p2_1024\.csv\)" \
        $cmd "$D/main_1024.csv" --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/x.csv"
done
expect_error "compare: a MEASURED that is not one of the parts is a usage error" 2 \
    "MEASURED '.*main_1024\.csv' is not one of the parts" \
    compare "$D/main_1024.csv" "$D/p1_1024.csv" --gear "$D/parts_csv_1024.gear" -o "$E2E_TMP/x"
expect_error "identify: without files = RECORDING stays required" 2 \
    "expected one RECORDING or MOTION file \(.*side_1024\.gear has no \[recording\] files =" \
    identify --gear "$D/side_1024.gear" -o "$E2E_TMP/x.csv"
expect_error "compare: without files = MEASURED stays required" 2 \
    "expected MEASURED and SIMULATED \(got 1 input\)" \
    compare "$D/p1_1024.csv" --gear "$D/side_1024.gear" -o "$E2E_TMP/x"
e2e_finish

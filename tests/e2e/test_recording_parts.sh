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
e2e_finish

# test_recording_forms.sh - the bundled recording re-exported as acquisition
# systems, pandas, NumPy and Excel write it (tests/e2e/recording_forms.py
# lists the shapes): each gives the exact MAT file's verdict and f, eta, xi
# (0.05 %, 0.5 %, 0.3 deg) at 1000, 1024 and 2048 Hz, or is refused with a
# message that says what to change; rows missing inside an event split it.
# Also: standard input, [recording] reader keys, units spelled as DAQ
# software spells them.
. tests/e2e/lib.sh

"$PYTHON" tests/e2e/recording_forms.py "$SHIMMY" "$E2E_TMP/forms" 1000 1024 2048 \
    > "$E2E_TMP/forms.log" 2>&1
cat "$E2E_TMP/forms.log"
grep -q '^\[  FAILED  \]' "$E2E_TMP/forms.log" && e2e_failures=$((e2e_failures + 1))
grep -q '^\[       OK \]' "$E2E_TMP/forms.log" || fail "recording_forms.py ran (see above)"

F="$E2E_TMP/forms/time_f4_1024.csv"
expect_stdout "info reports rate, start, resolution and residual of rounded times" \
    "^time base 1: source time, 15361 samples, t0 10 s, rate 1024 Hz, uniform; rate and start fitted to the times: resolution 0.0001 s, residual [0-9.e-]+ s" \
    info "$F"
expect_stdout "a recording on standard input" "^recording: - \(csv" info - < "$F"
e2e_finish

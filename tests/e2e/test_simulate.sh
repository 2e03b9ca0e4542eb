# test_simulate.sh - `shimmy simulate`: usage errors, the three files, same
# seed same bytes, and the bundled recordings are what the command writes.
. tests/e2e/lib.sh

T=$E2E_TMP
expect_stdout "simulate --help lists the scenarios" "^  flight228 " simulate --help
expect_error "unknown scenario is a usage error" 2 "unknown scenario 'nope'.*flight228" \
    simulate nope -o "$T/x.csv"
expect_error "negative seed is a usage error" 2 "--seed: '-1' is not a non-negative integer" \
    simulate shimmy -o "$T/x.csv" --seed -1
expect_error "non-numeric seed is a usage error" 2 "--seed: '1.5'" \
    simulate shimmy -o "$T/x.csv" --seed 1.5
expect_error "seed beyond 64 bits is a usage error" 2 "--seed: '18446744073709551616'" \
    simulate shimmy -o "$T/x.csv" --seed 18446744073709551616
expect_error "bad output extension is a usage error" 2 "'$T/x.txt': expected a file name ending in .csv or .mat" \
    simulate shimmy -o "$T/x.txt"
expect_error "missing -o is a usage error" 2 "expected -o RECORDING" simulate shimmy
expect_error "missing scenario is a usage error" 2 "expected a SCENARIO" simulate -o "$T/x.csv"
expect_error "-o without a value is a usage error" 2 "option '-o' needs a value" simulate shimmy -o
expect_error "--format with CSV is a usage error" 2 "--format applies to .mat" \
    simulate shimmy -o "$T/x.csv" --format v5
expect_error "unknown --format is a usage error" 2 "--format: 'v9'" \
    simulate shimmy -o "$T/x.mat" --format v9
expect_error "unknown option is a usage error" 2 "unknown option '--frobnicate'" \
    simulate shimmy -o "$T/x.csv" --frobnicate
expect_error "unwritable output is an error" 1 "$T/no/such/dir" \
    simulate shimmy -o "$T/no/such/dir/x.csv"

for s in flight228 shimmy damped forced quiet roll; do
    expect_status "simulate $s writes a CSV recording" 0 simulate "$s" -o "$T/$s.csv" --seed 3
    if [ -s "$T/$s.csv" ] && [ -s "$T/$s.gear" ] && [ -s "$T/$s.truth.json" ]; then
        ok "simulate $s writes recording, gear and truth files"
    else
        fail "simulate $s writes recording, gear and truth files"
    fi
done

run_shimmy simulate roll -o "$T/again.csv" --seed 3
if [ "$rc" -eq 0 ] && cmp -s "$T/roll.csv" "$T/again.csv" && cmp -s "$T/roll.gear" "$T/again.gear"; then
    ok "same seed writes the same bytes"
else
    fail "same seed writes the same bytes"
fi
run_shimmy simulate roll -o "$T/other.csv" --seed 4
if [ "$rc" -eq 0 ] && ! cmp -s "$T/roll.csv" "$T/other.csv"; then
    ok "another seed writes another recording"
else
    fail "another seed writes another recording"
fi

# The bundled recordings are exactly what the documented commands write.
run_shimmy simulate flight228 -o "$T/flight228.csv"
for f in flight228.csv flight228.gear flight228.truth.json; do
    if [ "$rc" -eq 0 ] && cmp -s "testdata/$f" "$T/$f"; then
        ok "bundled testdata/$f is reproduced by the command"
    else
        fail "bundled testdata/$f is reproduced by the command"
    fi
done
for f in testdata/flight228*; do
    size=$(wc -c <"$f")
    if [ "$size" -lt 4194304 ]; then ok "$f is under 4 MB"; else fail "$f is $size bytes"; fi
done

# The truth file is valid JSON with the documented verdict and flight 228's numbers.
if "$PYTHON" - "$T/flight228.truth.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
e = t["event"]
assert t["expected_verdict"] == "shimmy" and t["seed"] == 0
assert e["interior_start_s"] == 16.0 and abs(e["xi_deg"] - 220) < 1e-12
assert 12.2 <= e["interior"]["f_min_hz"] and e["interior"]["f_max_hz"] <= 13.5
assert 4.2 <= e["interior"]["lambda_min_m"] and e["interior"]["lambda_max_m"] <= 4.7
assert t["faults"]["clip"]["channel"] == "ACC_JD_Y" and t["faults"]["clip"]["t_s"] == 18.0
PY
then ok "truth file of flight228 holds the section 6.1 numbers"; else fail "truth file of flight228 holds the section 6.1 numbers"; fi
# The bundled recording is accepted by the analysis side: info validates the
# gear file against it (channels, units, layout observability) and sees the
# clipped lateral channel from t = 18 s.
expect_stdout "info validates the bundled recording with its gear file" \
    "^validation: ok" info testdata/flight228.csv --gear testdata/flight228.gear
expect_stdout "info sees ACC_JD_Y clipped from t = 18 s" \
    "^ACC_JD_Y .*CLIPPED [0-9]+/[0-9]+@18\.0" info testdata/flight228.csv --gear testdata/flight228.gear
e2e_finish

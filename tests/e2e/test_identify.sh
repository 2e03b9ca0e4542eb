# test_identify.sh - `shimmy identify` end to end: simulate -> identify on
# every scenario (flight228, shimmy, damped, forced, quiet, roll), with the
# noise and faults of testdata/README.md, from CSV and MAT v5 recordings and
# from motion files (CSV and MAT) written by `shimmy motion`; the
# characteristics table and the JSON summary are checked against the truth
# files by tests/e2e/check_identify.py (targets in its header: in the
# event's interior |df|/f < 1 %, |dlambda|/lambda < 2 %, |deta|/eta < 5 %,
# |dxi| < 3 deg; growth within 25 % and of the right sign; the expected
# verdict every time; the summary valid against tests/schema; windows over
# clipped samples marked). Seeds 1..SHIMMY_E2E_SEEDS (default 6) per
# scenario, the input kind cycling with the seed (CSV, MAT, motion CSV,
# motion MAT), so the script stays well under a minute on two cores; the
# array-level tests (tests/identify/test_char_scenarios.c) cover 20 seeds
# per scenario. Then section 6.1 (figure 6.11) on the bundled flight228 as
# CSV, MAT v5 and MAT v7.3, and the error cases with their messages.
. tests/e2e/lib.sh

T=$E2E_TMP
SEEDS=${SHIMMY_E2E_SEEDS:-6}
CASES=$T/cases
: >"$CASES"

# ---- usage errors (exit 2)
expect_stdout "identify --help" "Usage: shimmy identify RECORDING\|MOTION" identify --help
expect_stdout "identify -h documents --reference" "--reference MODEL" identify -h
expect_error "identify without input" 2 "shimmy identify: expected one RECORDING or MOTION" \
    identify
expect_error "identify without --gear" 2 "--gear GEAR is required" identify r.csv -o c.csv
expect_error "identify without -o" 2 "expected -o CHARACTERISTICS.csv" \
    identify r.csv --gear g.gear
expect_error "identify with two inputs" 2 "expected one input, got 'a.csv' and 'b.csv'" \
    identify a.csv b.csv --gear g.gear -o c.csv
expect_error "identify: unknown option" 2 "unknown option '--fast'" \
    identify r.csv --gear g.gear -o c.csv --fast
expect_error "identify: --json without a value" 2 "option '--json' needs a value" \
    identify r.csv --gear g.gear -o c.csv --json
expect_error "identify: unknown --reference" 2 "--reference: unknown tyre model 'brush'" \
    identify r.csv --gear g.gear -o c.csv --reference brush
expect_error "identify: --window-cycles below 1" 2 "--window-cycles: 0.5: must be in \\[1, 100\\]" \
    identify r.csv --gear g.gear -o c.csv --window-cycles 0.5
# the library's range, not a copy: 200 passed the old command-line check and
# failed in the analysis with exit 1
expect_error "identify: --window-cycles above the library's 100" 2 \
    "--window-cycles: 200: must be in \\[1, 100\\]" \
    identify r.csv --gear g.gear -o c.csv --window-cycles 200
expect_error "identify: --hop-cycles not positive" 2 "--hop-cycles: 0: must be in \\(0, 100\\]" \
    identify r.csv --gear g.gear -o c.csv --hop-cycles 0
expect_error "identify: --window-cycles not a number" 2 "--window-cycles: 'x' is not a number" \
    identify r.csv --gear g.gear -o c.csv --window-cycles x
expect_error "identify: --highpass not positive" 2 "--highpass: -1 Hz: must be > 0" \
    identify r.csv --gear g.gear -o c.csv --highpass -1
expect_error "identify: --band not LO,HI" 2 "--band: '40,5' is not LO,HI" \
    identify r.csv --gear g.gear -o c.csv --band 40,5
expect_error "identify: --highpass not a number" 2 "--highpass: 'abc' is not a number" \
    identify r.csv --gear g.gear -o c.csv --highpass abc

# ---- simulate -> identify over the scenarios and seeds
# run_case SCENARIO SEED: simulates, runs identify on the input kind of the
# seed, and appends the case for the checker.
run_case() {
    s=$1 k=$2
    b=$T/$s-$k
    case $((k % 4)) in
        1) rec=$b.csv in=$b.csv kind=csv ;;
        2) rec=$b.mat in=$b.mat kind=mat ;;
        3) rec=$b.csv in=$b.motion.csv kind=motion-csv ;;
        0) rec=$b.mat in=$b.motion.mat kind=motion-mat ;;
    esac
    if ! "$SHIMMY" simulate "$s" -o "$rec" --seed "$k" 2>"$T/err"; then
        fail "simulate $s seed $k"; return
    fi
    if [ "$in" != "$rec" ] &&
        ! "$SHIMMY" motion "$rec" --gear "$b.gear" -o "$in" 2>"$T/err"; then
        fail "motion $s seed $k"; sed 's/^/    /' "$T/err" | head -3; return
    fi
    if ! "$SHIMMY" identify "$in" --gear "$b.gear" -o "$b.char.csv" --json "$b.json" \
        >"$b.out" 2>"$T/err"; then
        fail "identify $s seed $k ($kind)"; sed 's/^/    /' "$T/err" | head -3; return
    fi
    echo "$s-$k-$kind $b.char.csv $b.json $b.truth.json $rec" >>"$CASES"
}

for s in flight228 shimmy damped forced quiet roll; do
    k=1
    while [ "$k" -le "$SEEDS" ]; do
        run_case "$s" "$k"
        k=$((k + 1))
    done
done

# the recording's verdict printed on stdout
if grep -q '^verdict: shimmy$' "$T/shimmy-1.out" && grep -q '^verdict: none$' "$T/quiet-1.out" &&
    grep -Eq '^event 1: [0-9.]+-[0-9.]+ s: shimmy \(f [0-9.]+ Hz' "$T/shimmy-1.out"; then
    ok "identify prints one line per event and the verdict"
else
    fail "identify prints one line per event and the verdict"; cat "$T/shimmy-1.out"
fi

# ---- section 6.1, figure 6.11: the bundled flight228 (seed 0) in each format
for f in flight228.csv flight228_v5.mat flight228_v73.mat; do
    b=$T/bundled-$f
    if "$SHIMMY" identify "testdata/$f" --gear "testdata/${f%.*}.gear" -o "$b.char.csv" \
        --json "$b.json" >/dev/null 2>"$T/err"; then
        # the clipped samples are found in the CSV (the MAT files hold the same samples)
        echo "bundled-$f $b.char.csv $b.json testdata/${f%.*}.truth.json testdata/flight228.csv fig611" \
            >>"$CASES"
    else
        fail "identify testdata/$f"; sed 's/^/    /' "$T/err" | head -3
    fi
done

# ---- settings given on the command line reach the summary
if "$SHIMMY" identify "$T/shimmy-1.csv" --gear "$T/shimmy-1.gear" -o "$T/opt.csv" \
    --json "$T/opt.json" --reference von_schlippe --window-cycles 6 --hop-cycles 2 \
    --band 6,30 --highpass 2 >/dev/null 2>"$T/err" &&
    "$PYTHON" - "$T/opt.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c, w = d["settings"]["characteristics"], d["windows"]
assert c["reference_model"] == "von_schlippe", c["reference_model"]
assert c["window_cycles"] == 6 and c["hop_cycles"] == 2
assert c["fit"]["band_lo_hz"] == 6 and c["fit"]["band_hi_hz"] == 30
assert d["settings"]["motion"]["highpass_hz"] == 2
assert abs(w["window_s"] * w["dominant_frequency_hz"] - 6) < 0.05, w
assert abs(w["hop_s"] * w["dominant_frequency_hz"] - 2) < 0.05, w
assert d["verdict"] == "shimmy"
PY
then ok "identify: options reach the summary's settings"
else fail "identify: options reach the summary's settings"; sed 's/^/    /' "$T/err" | head -3
fi

# ---- the checker over every case
"$PYTHON" tests/e2e/check_identify.py tests/schema/summary.schema.json "$CASES" \
    "$T/report" >"$T/check" 2>&1
cat "$T/check"
n_fail=$(grep -c '^\[  FAILED  \]' "$T/check")
n_ok=$(grep -c '^\[       OK \]' "$T/check")
e2e_failures=$((e2e_failures + n_fail))
if [ "$n_ok" -eq 0 ]; then fail "check_identify.py checked no case"; sed 's/^/    /' "$T/check" | tail -5; fi
echo "worst errors over $SEEDS seeds per scenario (targets 1 %, 2 %, 5 %, 3 deg, 25 %):"
cat "$T/report" 2>/dev/null

# ---- input errors (exit 1) with their messages
S=$T/shimmy-1
# no ground speed: a gear file with neither ground_speed nor wheel_speed channels
awk '/^\[channel (WS_IB|WS_OB|GS)\]/ { skip = 1; next } /^\[/ { skip = 0 } !skip' \
    "$S.gear" >"$T/nospeed.gear"
expect_error "identify: no ground speed" 1 \
    "nospeed.gear: no ground_speed or wheel_speed channel: the ground speed V is needed" \
    identify "$S.csv" --gear "$T/nospeed.gear" -o "$T/o.csv"
"$SHIMMY" motion "$S.csv" --gear "$T/nospeed.gear" -o "$T/nospeed.motion.csv" 2>/dev/null
expect_error "identify: motion file without ground speed" 1 \
    "nospeed.motion.csv: no ground speed \(no finite sample of the speed\)" \
    identify "$T/nospeed.motion.csv" --gear "$T/nospeed.gear" -o "$T/o.csv"
# no half contact length
grep -v '^half_contact_length' "$S.gear" >"$T/noa.gear"
expect_error "identify: gear file without half_contact_length" 1 \
    "noa.gear: \[tyre\] half_contact_length \(a, m\) is needed" \
    identify "$S.csv" --gear "$T/noa.gear" -o "$T/o.csv"
# too short a record: under the 1 s the integration needs, and under 3 windows
head -n 501 "$S.csv" >"$T/short.csv"
expect_error "identify: record too short for the motion" 1 \
    "the record is too short: 0.48[0-9]* s \(500 samples at 1024 Hz\)" \
    identify "$T/short.csv" --gear "$S.gear" -o "$T/o.csv"
head -n 1101 "$S.csv" >"$T/short2.csv"
expect_stdout "identify: record too short for an event: verdict none" \
    "verdict none: the record is too short for an event: 2 window" \
    identify "$T/short2.csv" --gear "$S.gear" -o "$T/o.csv"
# no usable event: the quiet landing gives verdict none with its reason
expect_stdout "identify: no oscillation: verdict none with its reason" \
    "verdict none: no oscillation above the thresholds: 0 of [0-9]+ usable windows meet yaw amplitude >= 0.05 deg" \
    identify "$T/quiet-1.csv" --gear "$T/quiet-1.gear" -o "$T/o.csv"
# unreadable inputs; a failed run leaves no output behind
rm -f "$T/o.csv" "$T/o.json"
expect_error "identify: missing recording" 1 "^shimmy: no/such.csv: cannot open" \
    identify no/such.csv --gear "$S.gear" -o "$T/o.csv" --json "$T/o.json"
expect_error "identify: missing gear file" 1 "^shimmy: no/such.gear: cannot open" \
    identify "$S.csv" --gear no/such.gear -o "$T/o.csv"
echo "not a MAT-file" >"$T/bad.mat"
expect_error "identify: not a MAT-file" 1 "bad.mat: not a MAT-file" \
    identify "$T/bad.mat" --gear "$S.gear" -o "$T/o.csv"
head -n 1 "$S.csv" >"$T/trunc.csv"
expect_error "identify: CSV without data rows" 1 "trunc.csv:[12]: no data rows after the header" \
    identify "$T/trunc.csv" --gear "$S.gear" -o "$T/o.csv" --json "$T/o.json"
# who names the file: a fault of a motion file's data names the motion file
head -n 300 "$T/shimmy-3.motion.csv" >"$T/few.motion.csv"
expect_error "identify: a too short motion file is named first" 1 \
    "^shimmy: [^ ]*few.motion.csv: record of .* is shorter than one analysis window" \
    identify "$T/few.motion.csv" --gear "$S.gear" -o "$T/few.csv"
head -c 3000 "$T/shimmy-3.motion.csv" >"$T/trunc.motion.csv"
expect_error "identify: truncated motion file" 1 "trunc.motion.csv:[0-9]+: " \
    identify "$T/trunc.motion.csv" --gear "$S.gear" -o "$T/o.csv"
if [ -e "$T/o.csv" ] || [ -e "$T/o.json" ]; then fail "identify: failed runs leave no output"
else ok "identify: failed runs leave no output"; fi
e2e_finish

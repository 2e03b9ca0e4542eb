# test_compare.sh - `shimmy compare` end to end (issue: measured versus
# simulated). Outputs are checked by tests/e2e/check_compare.py:
#  - the bundled flight228 against itself, and against its own motion file
#    (written by `shimmy motion`): shift 0, every difference 0,
#    Sprague-Geers errors 0;
#  - imposed differences: two closed-form motion files from
#    tests/e2e/gen_motion.py, the measured at 1024 Hz from t = 10 s with the
#    onset at 15 s, the simulated at 2000 Hz from t = 0 with the onset at
#    1.2 s (shift +13.8 s), frequency x 1.04, eta x 0.85, xi + 8 deg: the
#    reported shift, f, eta and xi differences within 0.03 s, 0.3 points,
#    2 points and 1 deg; the same with --shift given;
#  - flight228 against a simulation of it (a motion file made for the test
#    by gen_motion.py, at 400 Hz, started on its own clock as the thesis's
#    MECANO run: frequency too low, eta too small): the reports render, and
#    pdftotext finds the summary's numbers;
#  - flight228 against simulated accelerometers (`shimmy simulate flight228
#    --seed 5`, MAT, its own gear file): the eta and xi differences within 2
#    points and 1 deg of the difference of the two truth files;
#  - `shimmy simulate --model` (table 3.1 with free-play) at 2048 and 1000 Hz
#    against each other: with --shift 0 only the resampling's differences,
#    the automatic shift within 0.03 s; against flight228: refused (tyre);
#  - the refusals, each with its message and nothing left in OUTDIR: no
#    event on either side, no overlap after the shift, incompatible gear
#    files; a non-empty OUTDIR without --force; usage errors.
. tests/e2e/lib.sh

T=$E2E_TMP
GEN="$PYTHON tests/e2e/gen_motion.py"
CHECK="$PYTHON tests/e2e/check_compare.py"
G=testdata/flight228.gear
R=testdata/flight228.csv
printf '[tyre]\nhalf_contact_length = 0.085\nrelaxation_length = 3a\npneumatic_trail = 0.5a\n' \
    >"$T/tyre.gear"
printf '[tyre]\nhalf_contact_length = 0.1\nrelaxation_length = 3a\npneumatic_trail = 0.5a\n' \
    >"$T/other_tyre.gear"

# check NAME OUTDIR MODE [ARGS]: runs the checker on a finished OUTDIR
check() {
    name=$1; shift
    if $CHECK "$@" 2>"$T/check.err"; then ok "$name"; else
        fail "$name"; sed 's/^/    /' "$T/check.err" | head -8
    fi
}

# refused NAME REGEX ARGS...: exits 1 with the message, OUTDIR ($T/refused)
# not created
refused() {
    name=$1; regex=$2; shift 2
    rm -rf "$T/refused"
    run_shimmy compare "$@" -o "$T/refused"
    if [ "$rc" -eq 1 ] && grep -Eq -- "$regex" "$E2E_TMP/err" && [ ! -e "$T/refused" ] &&
        [ -z "$(ls -A "$T" | grep '^\.refused')" ]; then ok "$name"; else
        fail "$name (status $rc, expected 1, stderr matching '$regex', nothing written)"
        sed 's/^/    /' "$E2E_TMP/err" | head -5
        ls -A "$T" | sed 's/^/    /'
    fi
}

# ---- usage errors (exit 2)
expect_stdout "compare --help" "Usage: shimmy compare MEASURED SIMULATED" compare --help
expect_stdout "compare -h documents --shift" "--shift S" compare -h
expect_error "compare without inputs" 2 "expected MEASURED and SIMULATED \(got 0 inputs\)" \
    compare --gear "$G" -o "$T/x"
expect_error "compare with one input" 2 "expected MEASURED and SIMULATED \(got 1 input\)" \
    compare "$R" --gear "$G" -o "$T/x"
expect_error "compare without --gear" 2 "--gear GEAR is required" compare "$R" "$R" -o "$T/x"
expect_error "compare without -o" 2 "expected -o OUTDIR" compare "$R" "$R" --gear "$G"
expect_error "compare: --shift not a number" 2 "--shift: 'soon' is not a number" \
    compare "$R" "$R" --gear "$G" -o "$T/x" --shift soon
expect_error "compare: --shift twice" 2 "--shift" \
    compare "$R" "$R" --gear "$G" -o "$T/x" --shift 1 --shift 2
expect_error "compare: unknown option" 2 "unknown option '--fast'" \
    compare "$R" "$R" --gear "$G" -o "$T/x" --fast

# ---- a recording against itself, and against its motion file
expect_stdout "compare flight228 with itself" "^shift: \+0\.0000 s \(automatic\)" \
    compare "$R" "$R" --gear "$G" -o "$T/self"
check "flight228 against itself: shift 0, differences 0, S&G 0" "$T/self" self
"$SHIMMY" motion "$R" --gear "$G" -o "$T/f228.motion.csv" 2>"$T/err" || fail "motion flight228"
expect_stdout "compare flight228 with its motion file" "^pair 1: " \
    compare "$R" "$T/f228.motion.csv" --gear "$G" -o "$T/self_motion"
check "flight228 against its motion file: differences 0 (within 1e-6)" "$T/self_motion" self 1e-6

# ---- imposed differences
$GEN "$T/meas.csv" --rate 1024 --t0 10 --duration 15 --onset 15 --seed 1
$GEN "$T/sim.csv" --rate 2000 --t0 0 --duration 9 --onset 1.2 --f 13.52 --eta 0.3825 --xi 228 \
    --seed 2
expect_stdout "compare imposed differences" "^shift: \+13\.8" \
    compare "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" -o "$T/imposed"
check "imposed: shift, f, eta, xi within 0.03 s, 0.3, 2 points, 1 deg" "$T/imposed" \
    imposed 13.8 4.0 -15.0 8.0
expect_stdout "compare imposed differences, --shift given" "^shift: \+13\.8000 s \(given\)" \
    compare "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" -o "$T/imposed_shift" \
    --shift 13.8
check "imposed with --shift: the same differences" "$T/imposed_shift" imposed 13.8 4.0 -15.0 8.0

# ---- flight228 against a simulation of it (section 6.2)
$GEN "$T/sim228.csv" --rate 400 --t0 0 --duration 6 --onset 0.7 --f 11.6 --eta 0.38 --xi 222 \
    --amp 13 --grow 2.4 --decay 2.5 --v 57.1 --seed 3
expect_stdout "compare flight228 with a simulation" "^report: .*/report.pdf" \
    compare "$R" "$T/sim228.csv" --gear "$G" --sim-gear "$T/tyre.gear" -o "$T/f228sim"
check "flight228 against a simulation: reports render, pdftotext finds the numbers" \
    "$T/f228sim" render
if grep -q "frequency is [0-9.]* % lower" "$T/f228sim/comparison.json" &&
    grep -q "the lateral motion is too small relative to the yaw" "$T/f228sim/comparison.json"
then ok "flight228 against a simulation: summary says frequency lower, eta too small"
else fail "flight228 against a simulation: summary sentences"; fi

# ---- simulated accelerometers: flight228 against a variant of it from the
# generator (another seed: eta 0.4289 m, xi 223.9 deg in its truth file), a
# MAT recording with its own gear file
"$SHIMMY" simulate flight228 -o "$T/variant.mat" --seed 5 2>"$T/err" || fail "simulate variant"
expect_stdout "compare flight228 with simulated accelerometers (MAT)" "^pair 1: " \
    compare "$R" "$T/variant.mat" --gear "$G" --sim-gear "$T/variant.gear" -o "$T/variant"
check "simulated accelerometers: eta and xi differences as the truth files'" "$T/variant" \
    truth testdata/flight228.truth.json "$T/variant.truth.json"

# ---- `shimmy simulate --model`: the table 3.1 gear with free-play (a limit
# cycle near 16 Hz) simulated twice, at 2048 Hz (CSV) and 1000 Hz (MAT),
# each with the gear file it writes: with --shift 0 the differences are
# those of the resampling (f, eta, xi below 0.01 %, 0.05 %, 0.01 deg, S&G
# combined below 0.002), the automatic shift within 0.03 s of 0; the model's
# tyre (a = 0.4) against flight228's (a = 0.085) is refused
M=models/table_3_1_freeplay.ini
"$SHIMMY" simulate --model "$M" --speed 57 --duration 5 -o "$T/fp2048.csv" \
    --gear-out "$T/fp2048.gear" 2>"$T/err" || fail "simulate --model at 2048 Hz"
"$SHIMMY" simulate --model "$M" --speed 57 --duration 5 --rate 1000 -o "$T/fp1000.mat" \
    --gear-out "$T/fp1000.gear" 2>"$T/err" || fail "simulate --model at 1000 Hz"
expect_stdout "compare two simulate --model runs, --shift 0" "^pair 1: " \
    compare "$T/fp2048.csv" "$T/fp1000.mat" --gear "$T/fp2048.gear" \
    --sim-gear "$T/fp1000.gear" -o "$T/fp0" --shift 0
check "simulate --model at two rates, --shift 0: differences of the resampling only" \
    "$T/fp0" close 0 0.01 0.05 0.01 0.002
expect_stdout "compare two simulate --model runs, automatic shift" "^pair 1: " \
    compare "$T/fp2048.csv" "$T/fp1000.mat" --gear "$T/fp2048.gear" \
    --sim-gear "$T/fp1000.gear" -o "$T/fpauto"
check "simulate --model at two rates: automatic shift within 0.03 s" \
    "$T/fpauto" close 0.03 0.01 0.05 0.5 0.1
refused "refused: flight228 against a simulate --model gear of another tyre" \
    "incompatible gear files: tyre half contact length a 0.085 m \(measured\) against 0.4 m" \
    "$R" "$T/fp1000.mat" --gear "$G" --sim-gear "$T/fp1000.gear"

# ---- refusals: message, nothing written
$GEN "$T/quiet.csv" --rate 1000 --duration 10 --amp 0 --seed 4
refused "refused: simulation without an event" \
    "the simulation has no oscillation above the thresholds: yaw amplitude >= 0.05 deg" \
    "$R" "$T/quiet.csv" --gear "$G" --sim-gear "$T/tyre.gear"
refused "refused: measurement without an event" \
    "the measurement has no oscillation above the thresholds" \
    "$T/quiet.csv" "$T/sim.csv" --gear "$T/tyre.gear"
refused "refused: no overlap after the shift" \
    "no overlap after the shift: the measurement spans 10.000-25.000 s" \
    "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" --shift 1000
refused "refused: records overlap, events do not" \
    "no overlap after the shift: no simulated event" \
    "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" --shift 18.5
refused "refused: incompatible gear files" \
    "incompatible gear files: tyre half contact length a 0.085 m \(measured\) against 0.1 m" \
    "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" --sim-gear "$T/other_tyre.gear"
refused "refused: a missing simulated recording" "nothing.csv" \
    "$R" "$T/nothing.csv" --gear "$G"
mkdir -p "$T/empty"
run_shimmy compare "$T/meas.csv" "$T/quiet.csv" --gear "$T/tyre.gear" -o "$T/empty"
if [ "$rc" -eq 1 ] && [ -z "$(ls -A "$T/empty")" ]; then
    ok "refused into an existing empty OUTDIR: it stays empty"
else fail "refused into an existing empty OUTDIR (status $rc)"; ls -A "$T/empty"; fi
expect_error "a non-empty OUTDIR without --force" 1 "exists and is not empty: give --force" \
    compare "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" -o "$T/imposed"
echo stale >"$T/imposed/comparison.json"
expect_stdout "--force replaces the comparison" "^shift: " \
    compare "$T/meas.csv" "$T/sim.csv" --gear "$T/tyre.gear" -o "$T/imposed" --force
check "--force: the new comparison in place" "$T/imposed" imposed 13.8 4.0 -15.0 8.0
e2e_finish

# test_analyse.sh - `shimmy analyse`: the whole investigation on flight228,
# damped and quiet (every output file valid: tests/e2e/check_analyse.py),
# the OUTDIR rules (refuses a non-empty one without --force, replaces it as a
# whole with --force, leaves nothing on failure), usage and input errors.
# Interrupted runs: test_analyse_interrupt.sh.
. tests/e2e/lib.sh

T=$E2E_TMP
CHECK="$PYTHON tests/e2e/check_analyse.py"
F228="testdata/flight228.csv --gear testdata/flight228.gear"

expect_stdout "analyse --help" "^Usage: shimmy analyse RECORDING --gear GEAR -o OUTDIR" \
    analyse --help
expect_stdout "shimmy --help lists analyse" "^  analyse " --help
expect_error "analyse: missing --gear is a usage error" 2 "--gear GEAR is required" \
    analyse testdata/flight228.csv -o "$T/x"
expect_error "analyse: missing -o is a usage error" 2 "expected -o OUTDIR" \
    analyse $F228
expect_error "analyse: no recording is a usage error" 2 "expected one RECORDING" \
    analyse --gear testdata/flight228.gear -o "$T/x"
expect_error "analyse: unknown option" 2 "unknown option '--bogus'" \
    analyse $F228 -o "$T/x" --bogus
expect_error "analyse: --gear twice is a usage error" 2 "--gear" \
    analyse $F228 --gear testdata/flight228_v5.gear -o "$T/x"
expect_error "analyse: --highpass out of the library's range" 2 "--highpass: 0 Hz: must be > 0" \
    analyse $F228 -o "$T/x" --highpass 0
expect_error "analyse: unknown reference model" 2 "unknown tyre model 'nope'" \
    analyse $F228 -o "$T/x" --reference nope

# flight228: the section 6.1 event
# shellcheck disable=SC2086
run_shimmy analyse $F228 -o "$T/f228"
if [ "$rc" -eq 0 ] && grep -q "^verdict: shimmy$" "$T/out" &&
    grep -q "^report: $T/f228/report.html$" "$T/out" &&
    grep -q "^report: $T/f228/report.pdf$" "$T/out" &&
    grep -q "^event 1: .*: shimmy (f 1[23]\.[0-9]* Hz" "$T/out"
then ok "analyse flight228: verdict shimmy and the report's paths on stdout"
else fail "analyse flight228: stdout (status $rc)"; sed 's/^/    /' "$T/err" | head -5; fi
if $CHECK "$T/f228" shimmy 8 2>"$T/check.err"; then ok "analyse flight228: every output valid"
else fail "analyse flight228: outputs"; sed 's/^/    /' "$T/check.err" | head -10; fi
if [ -z "$(find "$T" -maxdepth 1 -name '.f228.tmp*')" ]; then ok "analyse: no temporary directory left"
else fail "analyse: temporary directory left behind"; fi
if grep -q '"t_touchdown_s": 12\.6' "$T/f228/summary.json" &&
    grep -q '"WS_OB": 14\.8' "$T/f228/summary.json"; then
    ok "analyse flight228: touchdown 12.6 s and the outboard spin-up after the bounce"
else fail "analyse flight228: landing events in summary.json"; fi

# the other scenarios
for s in damped quiet; do
    "$SHIMMY" simulate "$s" -o "$T/$s.csv" >/dev/null 2>&1
    want=$([ "$s" = quiet ] && echo none || echo "$s")
    run_shimmy analyse "$T/$s.csv" --gear "$T/$s.gear" -o "$T/out_$s"
    if [ "$rc" -eq 0 ] && grep -q "^verdict: $want$" "$T/out" &&
        $CHECK "$T/out_$s" "$want" 4 2>"$T/check.err"
    then ok "analyse $s: verdict $want, every output valid"
    else fail "analyse $s (status $rc)"; sed 's/^/    /' "$T/err" "$T/check.err" | head -10; fi
done
if [ -z "$(ls "$T/out_quiet/figures" | grep stability)" ] &&
    pdftotext "$T/out_quiet/report.pdf" - | grep -q "^No event"; then
    ok "analyse quiet: no stability plot, the report says why"
else fail "analyse quiet: no-event report"; fi

# OUTDIR rules
expect_error "analyse: a non-empty OUTDIR needs --force" 1 \
    "f228: exists and is not empty: give --force" analyse $F228 -o "$T/f228"
mkdir -p "$T/empty"
expect_status "analyse: an empty OUTDIR is fine" 0 analyse $F228 -o "$T/empty"
echo "my notes" >"$T/f228/notes.txt"
: >"$T/f228/figures/99_old.png"
before=$(stat -c %Y "$T/f228/report.pdf")
sleep 1
expect_status "analyse --force into a non-empty OUTDIR" 0 analyse $F228 -o "$T/f228" --force
if [ ! -e "$T/f228/notes.txt" ] && [ ! -e "$T/f228/figures/99_old.png" ] &&
    [ "$(stat -c %Y "$T/f228/report.pdf")" -gt "$before" ] &&
    $CHECK "$T/f228" shimmy 8 2>"$T/check.err"
then ok "analyse --force: the directory replaced as a whole (stale figures and other files gone)"
else fail "analyse --force"; sed 's/^/    /' "$T/check.err" | head -5; fi
: >"$T/afile"
expect_error "analyse: OUTDIR is a file" 1 "afile: exists and is not a directory" \
    analyse $F228 -o "$T/afile"

# bad input: a clear message, nothing written
expect_error "analyse: missing recording" 1 "no/such.csv" \
    analyse "$T/no/such.csv" --gear testdata/flight228.gear -o "$T/bad1"
# neither a nor the tyre data that give a from the strut load
grep -v -e half_contact_length -e unloaded_radius -e vertical_stiffness \
    testdata/flight228.gear >"$T/noa.gear"
expect_error "analyse: gear file without a" 1 "half_contact_length" \
    analyse testdata/flight228.csv --gear "$T/noa.gear" -o "$T/bad2"
printf 'time,x\n0,1\n0.001,2\n' >"$T/tiny.csv"
expect_error "analyse: recording without the gear's channels" 1 "tiny.csv" \
    analyse "$T/tiny.csv" --gear testdata/flight228.gear -o "$T/bad3"
if [ ! -e "$T/bad1" ] && [ ! -e "$T/bad2" ] && [ ! -e "$T/bad3" ] &&
    [ -z "$(find "$T" -maxdepth 1 -name '.bad*')" ] &&
    [ -z "$(find "$T" -maxdepth 1 -name '.f228.tmp*')" ]; then
    ok "analyse: a failed run leaves no OUTDIR and no temporary directory"
else fail "analyse: a failed run left files"; fi

e2e_finish

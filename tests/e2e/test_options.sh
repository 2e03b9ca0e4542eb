# test_options.sh - the analysis options of issue 13: an unknown --reference
# lists the ten model names; a --highpass at or above the band's lower edge
# is refused with the reason (identify and analyse); a repeated option is a
# usage error; and the report's polish: m/s² in the channel table, numbers
# rounded (no 0.017671458676442587), human model names in the verdict, no
# DESIGN.md, whole words in table cells, page N of M.
. tests/e2e/lib.sh
T=$E2E_TMP
REC=testdata/flight228.csv
G=testdata/flight228.gear
names="straight_tangent, segel, von_schlippe, smiley, parabolic, kluiters, rogers, keldysh, moreland, modified_moreland"
for cmd in identify analyse; do
    expect_error "$cmd: unknown --reference lists the models" 2 \
        "--reference: unknown tyre model 'brush' \(the models: $names\)" \
        $cmd "$REC" --gear "$G" -o "$T/o" --reference brush
    expect_error "$cmd: --highpass at the band's lower edge" 2 \
        "--highpass 5 Hz is at or above the lower edge of the shimmy band \(5 Hz\): the double integration's high-pass would remove the oscillation" \
        $cmd "$REC" --gear "$G" -o "$T/o" --highpass 5
    expect_error "$cmd: --gear twice" 2 "gear" $cmd "$REC" --gear "$G" --gear "$G" -o "$T/o"
done
expect_error "identify: --highpass above a raised band edge" 2 "--highpass 7 Hz is at or above the lower edge of the shimmy band \(6 Hz\)" \
    identify "$REC" --gear "$G" -o "$T/o" --band 6,30 --highpass 7
expect_status "identify: --highpass below a raised band edge" 0 \
    identify "$REC" --gear "$G" -o "$T/c.csv" --band 6,30 --highpass 3

run_shimmy analyse "$REC" --gear "$G" -o "$T/rep"
if [ "$rc" -eq 0 ] && command -v pdftotext >/dev/null 2>&1; then
    pdftotext -layout "$T/rep/report.pdf" "$T/r.txt"
    grep -q "g → m/s²" "$T/r.txt" && ! grep -q "m/s^2" "$T/r.txt" && ok "report: m/s² in the channel table" ||
        fail "report: m/s^2 typography"
    ! grep -q "0.017671458676442587" "$T/r.txt" && grep -q "piston area 0.01767 m²" "$T/r.txt" &&
        ok "report: numbers rounded (piston area 0.01767 m²)" || fail "report: unrounded numbers"
    grep -q "W = 0 circle of the straight tangent" "$T/r.txt" && ok "report: human model name in the verdict" ||
        fail "report: model identifier in prose"
    grep -q "strut_deflection " "$T/r.txt" && ! grep -q "strut_deflectio$" "$T/r.txt" &&
        ok "report: no word wrapped inside a table cell" || fail "report: strut_deflection wrapped"
    ! grep -q "DESIGN.md" "$T/r.txt" && ok "report: does not cite DESIGN.md" || fail "report cites DESIGN.md"
    # no page starts with a lone line that ends the paragraph of the previous page
    "$PYTHON" - "$T/rep/report.pdf" <<'PY' && ok "report: every page footer says page N of M" || fail "report: page N of M"
import subprocess, sys
n = int([l.split()[-1] for l in subprocess.run(['pdfinfo', sys.argv[1]], capture_output=True, text=True).stdout.splitlines() if l.startswith('Pages:')][0])
for k in range(1, n + 1):
    t = subprocess.run(['pdftotext', '-f', str(k), '-l', str(k), sys.argv[1], '-'], capture_output=True, text=True).stdout
    assert 'page %d of %d' % (k, n) in t, k
PY
else
    fail "analyse for the report checks (status $rc)"
fi
e2e_finish

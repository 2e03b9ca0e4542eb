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

# --from/--to on every analysing command; repeats; analyse takes the identify options
run_shimmy identify "$REC" --gear "$G" -o "$T/c.csv" --json "$T/s.json" --from 14 --to 19
if [ "$rc" -eq 0 ] && "$PYTHON" - "$T/c.csv" "$T/s.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert float(rows[0]['t_start_s']) >= 14.0 - 1e-9 and float(rows[-1]['t_end_s']) <= 19.0 + 1e-9, (rows[0]['t_start_s'], rows[-1]['t_end_s'])
d = json.load(open(sys.argv[2]))
e = d['events'][0]
# the yaw-only windows after the clip at 18 s up to the end at 19 s are not the event's end
assert 15.3 < e['t_start_s'] < 16.2 and e['t_end_s'] < 18.1, (e['t_start_s'], e['t_end_s'])
PY
then ok "identify --from 14 --to 19: windows and events inside the range"
else fail "identify --from/--to (status $rc)"; fi
run_shimmy motion "$REC" --gear "$G" -o "$T/m.csv" --from 15 --to 16
if [ "$rc" -eq 0 ] && "$PYTHON" - "$T/m.csv" <<'PY'
import sys
rows = [l for l in open(sys.argv[1]) if not l.startswith('#')][1:]
t = [float(r.split(',')[0]) for r in rows]
assert abs(t[0] - 15.0) < 1e-9 and abs(t[-1] - 16.0) < 1e-9 and len(t) == 1025, (t[0], t[-1], len(t))
PY
then ok "motion --from 15 --to 16: 1025 samples from 15 to 16 s"
else fail "motion --from/--to (status $rc)"; fi
run_shimmy analyse "$REC" --gear "$G" -o "$T/rep2" --band 6,30 --window-cycles 5 --hop-cycles 2 --from 12
if [ "$rc" -eq 0 ] && "$PYTHON" - "$T/rep2/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = d['settings']['characteristics']
assert c['fit']['band_lo_hz'] == 6 and c['fit']['band_hi_hz'] == 30, c['fit']
assert c['window_cycles'] == 5 and c['hop_cycles'] == 2, c
assert d['settings']['motion'] is not None
assert '--from 12' in d['provenance']['command_line']
PY
then ok "analyse --band --window-cycles --hop-cycles --from: in the summary's settings"
else fail "analyse identify options (status $rc)"; fi
expect_error "identify --from past the end" 1 "--from/--to \(30 s to the end\) leave 0 sample\(s\) of time base 1 \(it spans 10-25 s\)" \
    identify "$REC" --gear "$G" -o "$T/c.csv" --from 30
expect_error "identify --from after --to" 1 "--from 16 s is not before --to 15 s" \
    identify "$REC" --gear "$G" -o "$T/c.csv" --from 16 --to 15
for opt in "--window-cycles 4" "--hop-cycles 1" "--band 5,40" "--from 1" "--to 20" "--highpass 2" "--reference segel"; do
    for cmd in identify analyse; do
        expect_error "$cmd: $opt twice" 2 "${opt%% *} given twice" $cmd "$REC" --gear "$G" -o "$T/o" $opt $opt
    done
done
expect_error "motion: --from twice" 2 "--from given twice" motion "$REC" --gear "$G" -o "$T/m.csv" --from 1 --from 2
expect_error "analyse: --force twice" 2 "--force given twice" analyse "$REC" --gear "$G" -o "$T/o" --force --force
"$SHIMMY" motion "$REC" --gear "$G" -o "$T/f.motion.csv" >/dev/null 2>&1
expect_error "identify of a motion file with --from" 1 "--from/--to apply to recordings, not to a motion file" \
    identify "$T/f.motion.csv" --gear "$G" -o "$T/c.csv" --from 12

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

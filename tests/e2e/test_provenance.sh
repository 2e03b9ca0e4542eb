# test_provenance.sh - identification and provenance of a result (issue 13):
# the [case] section of the gear file in the summary and the report's title
# block; the SHA-256 of the recording and the gear file against sha256sum;
# the command line, version and build commit; "page N of M" on every PDF
# page; [case] errors (unknown key, a key twice, the section twice).
. tests/e2e/lib.sh
T=$E2E_TMP
REC=testdata/flight228.csv
{
    printf '[case]\naircraft = Fokker 100 (PH-ABC)\nflight = 228\ntest_point = rec. 23\n'
    printf 'gear_position = right main gear\ncase_number = SH-2000-06\n'
    printf 'analyst = A. Analyst\nreviewer = R. Reviewer\nrevision = B\n\n'
    cat testdata/flight228.gear
} >"$T/case.gear"

run_shimmy analyse "$REC" --gear "$T/case.gear" -o "$T/rep"
[ "$rc" -eq 0 ] && ok "analyse with [case]" || { fail "analyse with [case] (status $rc)"; sed 's/^/    /' "$E2E_TMP/err"; }
rec_sha=$(sha256sum "$REC" | cut -d' ' -f1)
gear_sha=$(sha256sum "$T/case.gear" | cut -d' ' -f1)
if "$PYTHON" - "$T/rep/summary.json" "$rec_sha" "$gear_sha" "$T" <<'PY'
import json, subprocess, sys
d = json.load(open(sys.argv[1]))
pv = d['provenance']
assert pv['recording_sha256'] == sys.argv[2], pv
assert pv['gear_sha256'] == sys.argv[3], pv
assert pv['command_line'] == 'shimmy analyse testdata/flight228.csv --gear %s/case.gear -o %s/rep' % (sys.argv[4], sys.argv[4]), pv['command_line']
assert pv['version'] == d['version']
# the build commit is a commit of this repository (git describe of the build;
# HEAD may have moved since), or "unknown" outside git
bc = pv['build_commit']
assert bc != ''
if bc != 'unknown':
    h = bc.split('-dirty')[0].split('-g')[-1]
    r = subprocess.run(['git', 'cat-file', '-e', h + '^{commit}'], capture_output=True)
    assert r.returncode == 0, bc
c = d['case']
assert c == {'aircraft': 'Fokker 100 (PH-ABC)', 'flight': '228', 'test_point': 'rec. 23',
             'gear_position': 'right main gear', 'case_number': 'SH-2000-06',
             'analyst': 'A. Analyst', 'reviewer': 'R. Reviewer', 'revision': 'B'}, c
PY
then ok "summary: hashes match sha256sum, command line, build, [case]"
else fail "summary provenance"; fi

if command -v pdftotext >/dev/null 2>&1; then
    pdftotext -layout "$T/rep/report.pdf" "$T/r.txt"
    pages=$(pdfinfo "$T/rep/report.pdf" | sed -n 's/^Pages: *//p')
    n=$(grep -c "page [0-9]* of $pages\$" "$T/r.txt")
    [ "$n" -eq "$pages" ] && ok "PDF: page N of $pages on all $pages pages" || fail "PDF page N of M ($n of $pages)"
    sed -n '1,/^ *Verdict/p' "$T/r.txt" | tr -s ' ' >"$T/title.txt"
    if grep -q "Aircraft Fokker 100 (PH-ABC)" "$T/title.txt" && grep -q "Case number SH-2000-06" "$T/title.txt" &&
       grep -q "Reviewer R. Reviewer" "$T/title.txt" && grep -q "$rec_sha" "$T/r.txt" &&
       grep -q "shimmy analyse testdata/flight228.csv" "$T/title.txt"
    then ok "PDF title block: [case], recording SHA-256, command"
    else fail "PDF title block"; head -30 "$T/title.txt" | sed 's/^/    /'; fi
fi
grep -q "$gear_sha" "$T/rep/report.html" && grep -q "SH-2000-06" "$T/rep/report.html" &&
    ! grep -q "DESIGN.md" "$T/rep/report.html" && ok "HTML: gear SHA-256, [case], no DESIGN.md" ||
    fail "HTML provenance / DESIGN.md cited"

ls "$T/rep/figures/"*_layout.svg "$T/rep/figures/"*_layout.png >/dev/null 2>&1 &&
    grep -q "Sensor layout of the gear file in the gear frame" "$T/rep/report.html" &&
    ok "report: the sensor layout figure" || fail "report: no layout figure"

# identify --json carries the same
run_shimmy identify "$REC" --gear "$T/case.gear" -o "$T/c.csv" --json "$T/s.json"
if [ "$rc" -eq 0 ] && "$PYTHON" -c "
import json,sys; d=json.load(open('$T/s.json'))
assert d['provenance']['recording_sha256']=='$rec_sha' and d['case']['flight']=='228'"
then ok "identify --json: provenance and case"; else fail "identify --json provenance"; fi

# [case] errors
printf '[case]\nairplane = X\n' >"$T/bad1.gear"
expect_error "[case]: unknown key" 1 "bad1.gear:2: unknown key 'airplane' in \[case\] \(expected aircraft, flight" \
    info "$REC" --gear "$T/bad1.gear"
printf '[case]\nflight = 1\nflight = 2\n' >"$T/bad2.gear"
expect_error "[case]: a key twice" 1 "bad2.gear:3: \[case\] flight given twice \(first at line 2\)" \
    info "$REC" --gear "$T/bad2.gear"
printf '[case]\nflight = 1\n[case]\n' >"$T/bad3.gear"
expect_error "[case]: the section twice" 1 "bad3.gear:3: section \[case\] appears twice" \
    info "$REC" --gear "$T/bad3.gear"
e2e_finish

# test_plausibility.sh - the gear-file slips of issue 13 on the bundled
# flight228 (and on `shimmy simulate roll` for the roll sensor left out) are
# caught with their numbers:
#  - positions in mm: an error naming the file, line and channel with the
#    metre values (analysis and `info`, which still prints everything and
#    exits 1);
#  - one lateral axis reversed (ACC_JD_Y axis = y) and the inboard/outboard
#    y swapped (aircraft body axes): the verdict flips to "other", and the
#    axis sensitivity names ACC_JD_Y: with it reversed the event would be
#    inside the circle (eta 0.451 m, xi 220 deg, the right answer);
#  - a reversed longitudinal axis (ACC_WI_X axis = -x): the warning with the
#    gain's wrong sign;
#  - a wheel-speed unit slip (rpm read as rad/s): the ratio to the ground
#    speed;
#  - the roll sensor of the roll scenario left out: the roll bound contains
#    the truth (eta, xi of the truth file);
#  - a redundant layout (roll scenario plus a copy of ACC_JD_Y, then that
#    copy reversed): consistent, then the disagreement reported;
#  - the inboard/outboard sides swapped: the re-run with every y position
#    negated finds the verdict shimmy and names the frame;
#  - the correct file: no warning, and the summary's plausibility block.
. tests/e2e/lib.sh
T=$E2E_TMP
REC=testdata/flight228.csv
G=testdata/flight228.gear

"$PYTHON" - "$G" "$T" <<'PY'
import sys
g, t = sys.argv[1], sys.argv[2]
s = open(g).read()
def section(s, name):
    i = s.index('[channel %s]' % name)
    j = s.find('\n[', i + 1)
    return i, (len(s) if j < 0 else j + 1)
def edit(s, name, old, new):
    i, j = section(s, name)
    body = s[i:j]
    assert old in body, (name, old)
    return s[:i] + body.replace(old, new, 1) + s[j:]
open(t + '/jdy.gear', 'w').write(edit(s, 'ACC_JD_Y', 'axis = -y', 'axis = y'))
w = edit(s, 'ACC_WI_X', 'position = 0 0.38 0', 'position = 0 -0.38 0')
w = edit(w, 'ACC_WO_X', 'position = 0 -0.38 0', 'position = 0 0.38 0')
open(t + '/swap.gear', 'w').write(w)
m = edit(s, 'ACC_JD_X', 'position = 0.2 0 0.35', 'position = 200 0 350')
m = edit(m, 'ACC_JD_Y', 'position = 0.2 0 0.35', 'position = 200 0 350')
open(t + '/mm.gear', 'w').write(m)
open(t + '/wix.gear', 'w').write(edit(s, 'ACC_WI_X', 'axis = x', 'axis = -x'))
open(t + '/rpm.gear', 'w').write(edit(s, 'WS_IB', 'unit = rad/s', 'unit = rpm'))
PY

# ---- positions in mm
expect_error "mm positions: analysis refused with the metre values" 1 \
    "mm.gear:22: \[channel ACC_JD_X\] position \(200, 0, 350\) m is 403.1 m from the axle centre.*looks like mm; in metres it would be \(0.2, 0, 0.35\) m" \
    identify "$REC" --gear "$T/mm.gear" -o "$T/c.csv"
run_shimmy info "$REC" --gear "$T/mm.gear"
if [ "$rc" -eq 1 ] && grep -q "plausibility: error: .*ACC_JD_Y.*looks like mm" "$E2E_TMP/out" &&
   grep -q "validation: FAILED" "$E2E_TMP/out"; then ok "info: mm positions an error, exit 1"
else fail "info: mm positions (status $rc)"; fi

# ---- reversed lateral axis / body axes: the verdict flips, the sensitivity names the sensor
for slip in jdy swap; do
    run_shimmy identify "$REC" --gear "$T/$slip.gear" -o "$T/c.csv" --json "$T/$slip.json"
    if [ "$rc" -eq 0 ] && grep -q "^verdict: other" "$E2E_TMP/out" &&
       grep -q "^check: with ACC_JD_Y reversed the event would be inside the circle (verdict shimmy instead of other: eta 0.45[01] m, xi 220 deg): check its mounting" "$E2E_TMP/out"
    then ok "$slip: verdict other, and ACC_JD_Y named by the axis sensitivity"
    else fail "$slip: axis sensitivity (status $rc)"; sed 's/^/    /' "$E2E_TMP/out"; fi
done

# ---- the sides swapped (body axes): the y-mirrored re-run says so
run_shimmy identify "$REC" --gear "$T/swap.gear" -o "$T/c.csv" --json "$T/swapm.json"
if [ "$rc" -eq 0 ] && grep -q "^check: with every sensor's y position negated (the inboard and outboard sides swapped, as a gear file in aircraft body axes, y to the right, has them) the event would be inside the circle (verdict shimmy instead of other: eta 0.45[01] m, xi 220 deg): check that the gear file uses the gear frame, y to the left" "$E2E_TMP/out" &&
   "$PYTHON" -c "
import json; m = json.load(open('$T/swapm.json'))['plausibility']['y_mirrored']
assert m['changed'] and m['verdict'] == 'shimmy', m"
then ok "swap: the y-mirrored re-run finds the right answer and names the frame"
else fail "swap: y-mirrored re-run (status $rc)"; fi

# ---- reversed longitudinal axis
run_shimmy info "$REC" --gear "$T/wix.gear"
if [ "$rc" -eq 0 ] && grep -q "plausibility: warning: .*wix.gear:34: \[channel ACC_WI_X\] reads -0.9[0-9] m/s² .* gain -0.9[0-9], the wrong sign: its x axis looks reversed" "$E2E_TMP/out" &&
   grep -q "validation: ok, with warnings" "$E2E_TMP/out"
then ok "reversed x axis: warning with the gain"
else fail "reversed x axis (status $rc)"; grep plausib "$E2E_TMP/out" | sed 's/^/    /'; fi
expect_stdout "reversed x axis: identify prints the warning" \
    "^warning: .*ACC_WI_X.*its x axis looks reversed" identify "$REC" --gear "$T/wix.gear" -o "$T/c.csv"

# ---- wheel speed unit
expect_stdout "wheel speed in the wrong unit: ratio to the ground speed" \
    "plausibility: warning: .*\[channel WS_IB\] x rolling_radius 0.55 m = 0.105 x the ground speed GS" \
    info "$REC" --gear "$T/rpm.gear"

# ---- the correct file: no warnings, summary block
run_shimmy identify "$REC" --gear "$G" -o "$T/c.csv" --json "$T/ok.json"
if [ "$rc" -eq 0 ] && ! grep -q "^warning:" "$E2E_TMP/out" &&
   "$PYTHON" - "$T/ok.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
p = d['plausibility']
assert all(c['level'] == 'note' for c in p['checks']), p['checks']
ax = {a['channel']: a for a in p['axis_sensitivity']}
assert sorted(ax) == ['ACC_JD_X', 'ACC_JD_Y', 'ACC_WI_X', 'ACC_WO_X'], ax
assert not ax['ACC_JD_X']['changed'] and ax['ACC_JD_X']['verdict'] == 'shimmy'
assert ax['ACC_JD_Y']['changed'] and ax['ACC_JD_Y']['verdict'] == 'other'
lon = [c for c in p['checks'] if c['check'] == 'longitudinal']
assert len(lon) == 3, lon
rb = p['roll_bound']
# section 6.1's layout: the lateral accelerometer 0.35 m above the axle, R = 0.52 m
assert abs(rb['y_c_error_m_per_rad'] - 0.87) < 1e-9, rb
assert rb['eta_min_m'] < 0.451 < rb['eta_max_m'], rb
PY
then ok "flight228: no warnings; summary plausibility (sensitivity, roll bound 0.87 m/rad)"
else fail "flight228 plausibility summary (status $rc)"; fi

# ---- roll sensor left out: the bound contains the truth
"$SHIMMY" simulate roll -o "$T/roll.csv" --seed 2 >/dev/null 2>&1
"$PYTHON" - "$T" <<'PY'
import sys
t = sys.argv[1]
s = open(t + '/roll.gear').read()
i = s.index('[channel ACC_UP_Y]'); j = s.find('\n[', i + 1) + 1
open(t + '/noroll.gear', 'w').write(s[:i] + s[j:])
# redundant: three more lateral accelerometers beside ACC_UP_Y (its reading
# copied into the recording), all right, then the last one reversed
body = s[i:j]
copies = ''.join(body.replace('[channel ACC_UP_Y]', '[channel UP%d]' % k) for k in (1, 2, 3))
open(t + '/red.gear', 'w').write(s + '\n' + copies)
rev = s + '\n' + copies.replace('[channel UP3]\nrole', '[channel UP3]\nrole', 1)
k = rev.index('[channel UP3]'); a = rev.index('axis = y', k)
open(t + '/redrev.gear', 'w').write(rev[:a] + 'axis = -y' + rev[a + 8:])
import csv
rows = list(csv.reader(open(t + '/roll.csv')))
hdr = [r for r in rows if r and not r[0].startswith('#')][0]
c = [k for k, h in enumerate(hdr) if h.split(' ')[0] == 'ACC_UP_Y'][0]
out = []
seen = False
for r in rows:
    if r and not r[0].startswith('#'):
        r = r + [r[c]] * 3 if seen else r + ['UP%d [m/s^2]' % k for k in (1, 2, 3)]
        seen = True
    out.append(r)
csv.writer(open(t + '/red.csv', 'w', newline='')).writerows(out)
PY
run_shimmy info "$T/red.csv" --gear "$T/red.gear"
if [ "$rc" -eq 0 ] && grep -q "plausibility: note: the redundant accelerometer layout is consistent" "$E2E_TMP/out"
then ok "redundant layout: consistent"
else fail "redundant layout consistent (status $rc)"; grep -E "plausib|shimmy:" "$E2E_TMP/out" "$E2E_TMP/err" | sed 's/^/    /'; fi
expect_stdout "redundant layout: the reversed sensor named by its residual" \
    "plausibility: warning: UP3 does not fit the other accelerometers: least-squares residual .*check its position and axis" \
    info "$T/red.csv" --gear "$T/redrev.gear"
run_shimmy identify "$T/roll.csv" --gear "$T/noroll.gear" -o "$T/c.csv" --json "$T/noroll.json"
if [ "$rc" -eq 0 ] && grep -q "^check: roll is not observable and assumed zero; a roll amplitude up to 0.5 x the yaw amplitude" "$E2E_TMP/out" &&
   "$PYTHON" - "$T/noroll.json" "$T/roll.truth.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); tr = json.load(open(sys.argv[2]))
rb = d['plausibility']['roll_bound']
eta, xi = tr['event']['eta_m'], tr['event']['xi_deg']
ev = d['events'][rb['event'] - 1]
# the estimate without roll is off (the issue's slip) ...
assert abs(ev['eta_m'] - eta) / eta > 0.1 or abs(ev['xi_deg'] - xi) > 10, (ev['eta_m'], ev['xi_deg'])
# ... and the bound holds the truth
assert rb['eta_min_m'] <= eta <= rb['eta_max_m'], (rb, eta)
assert rb['xi_min_deg'] <= xi <= rb['xi_max_deg'] or rb['xi_min_deg'] <= xi - 360 <= rb['xi_max_deg'], (rb, xi)
PY
then ok "roll left out: the roll bound holds the truth"
else fail "roll left out: roll bound (status $rc)"; sed 's/^/    /' "$E2E_TMP/out"; fi

# ---- the layout figure
run_shimmy info "$REC" --gear "$G" -o "$T/layout.svg"
if [ "$rc" -eq 0 ] && [ -s "$T/layout.svg" ] && grep -q "<svg" "$T/layout.svg" &&
   "$PYTHON" - "$T/layout.svg" <<'PY'
import sys, re
s = open(sys.argv[1], encoding="utf-8").read()
# cairo draws the text as glyphs: the names are not in the file as text, but
# every sensor adds a marker and an arrow head: more filled paths than without
assert s.count("<path") > 40, s.count("<path")
PY
then ok "info -o layout.svg writes the layout figure"
else fail "info -o layout.svg (status $rc)"; sed 's/^/    /' "$E2E_TMP/err"; fi
expect_status "info -o layout.png" 0 info "$REC" --gear "$G" -o "$T/layout.png"
[ "$(head -c 4 "$T/layout.png" | od -An -c | tr -d ' ')" = "211PNG" ] && ok "layout.png is a PNG" || fail "layout.png is not a PNG"
expect_error "info -o without --gear" 2 "-o LAYOUT needs --gear GEAR" info "$REC" -o "$T/l.svg"
expect_error "info -o twice" 2 "-o given twice" info "$REC" --gear "$G" -o "$T/a.svg" -o "$T/b.svg"
expect_error "info -o with an unknown extension" 1 "l.txt" info "$REC" --gear "$G" -o "$T/l.txt"

e2e_finish

#!/bin/sh
# test_screen.sh - shimmy screen: a campaign of synthetic recordings of every
# scenario (verdicts against their truth files) plus broken entries (truncated
# MAT, a CSV of text, a gear file naming a missing channel, a missing file, a
# worker that crashes and one that hangs, by the worker's test hook); resume
# by content hash; SIGKILL and restart; shards run separately and under GNU
# parallel, merged; the campaign page; the manifest's model column (the gear
# model's stability at each event's speed against `shimmy stability`); an
# entry's report against `shimmy analyse`; usage and manifest errors.
. "$(dirname "$0")/lib.sh"
T=$E2E_TMP
# wall-clock limit of the hanging entry (generous for a busy or sanitised build)
TIMEOUT=${SCREEN_TIMEOUT:-5}
D=$T/data
mkdir -p "$D"

# ---------------------------------------------------------------- data --
for s in flight228 shimmy damped forced quiet roll; do
    "$SHIMMY" simulate $s -o "$D/$s.csv" >/dev/null || fail "simulate $s"
    "$SHIMMY" simulate $s -o "$D/${s}_1.mat" --seed 1 >/dev/null || fail "simulate $s seed 1"
done
"$SHIMMY" simulate roll -o "$D/roll_73.mat" --format v73 --seed 2 >/dev/null || fail "simulate v73"
head -c 3000 "$D/shimmy_1.mat" > "$D/truncated.mat"
printf 'time,ACC_JD_Y\nhello,world\nfoo,bar\n' > "$D/text.csv"
sed 's/^\[channel ACC_JD_Y\]/[channel ACC_NOPE_Y]/' "$D/shimmy.gear" > "$D/nochan.gear"
M=$T/campaign.csv
{
    echo "id,recording,gear"
    for s in flight228 shimmy damped forced quiet roll; do
        echo "$s,data/$s.csv,data/$s.gear"
        echo "${s}_1,data/${s}_1.mat,data/${s}_1.gear"
    done
    echo "roll_73,data/roll_73.mat,data/roll_73.gear"
    echo "truncated,data/truncated.mat,data/shimmy_1.gear"
    echo "text,data/text.csv,data/shimmy.gear"
    echo "nochan,data/shimmy.csv,data/nochan.gear"
    echo "missing,data/not_there.csv,data/shimmy.gear"
    echo "crash,data/shimmy.csv,data/shimmy.gear"
    echo "hang,data/damped.csv,data/damped.gear"
} > "$M"
export SHIMMY_SCREEN_FAULT="crash:crash,hang:hang"

# check_campaign DIR NAME: every good entry ok with its truth file's verdict,
# every broken one error with its message
check_campaign() {
    "$PYTHON" - "$1/campaign.csv" "$D" <<'EOF'
import csv, json, re, sys
rows = {r["id"]: r for r in csv.DictReader(open(sys.argv[1]))}
bad = []
if len(rows) != 19:
    bad.append("%d rows, expected 19" % len(rows))
good = [s + t for s in ("flight228", "shimmy", "damped", "forced", "quiet", "roll")
        for t in ("", "_1")] + ["roll_73"]
for g in good:
    r = rows.get(g)
    truth = json.load(open("%s/%s.truth.json" % (sys.argv[2], g)))
    if r is None or r["status"] != "ok" or r["verdict"] != truth["expected_verdict"]:
        bad.append("%s: %s (expected ok, %s)" % (g, r and (r["status"], r["verdict"], r["error"]),
                                                   truth["expected_verdict"]))
    elif r["verdict"] != "none" and not (r["f_hz"] and float(r["events"]) >= 1):
        bad.append("%s: no decisive event fields" % g)
    elif r["verdict"] == "none" and (r["f_hz"] or r["events"] != "0"):
        bad.append("%s: verdict none with event fields" % g)
want = {"truncated": r"truncated\.mat: .*truncated or corrupt",
        "text": r"text\.csv:\d+: .*holds text",
        "nochan": r"nochan\.gear:\d+: channel 'ACC_NOPE_Y' is not in",
        "missing": r"not_there\.csv: cannot open: No such file",
        "crash": r"the worker crashed: signal 11 \(Segmentation fault\)",
        "hang": r"timed out: still running after \d+ s \(--timeout\)"}
for k, rx in want.items():
    r = rows.get(k)
    if r is None or r["status"] != "error" or not re.search(rx, r["error"]) or r["verdict"]:
        bad.append("%s: %s (expected error matching %s)" % (k, r and (r["status"], r["error"]), rx))
for b in bad:
    print("    " + b)
sys.exit(1 if bad else 0)
EOF
    if [ $? -eq 0 ]; then ok "$2"; else fail "$2"; fi
}

# entry_stamp DIR: the entries' entry.json contents, one hash per entry
entry_stamp() {
    for f in "$1"/entries/*/entry.json; do
        printf '%s %s\n' "$(basename "$(dirname "$f")")" "$(sha256sum < "$f" | cut -c1-16)"
    done
}

# ----------------------------------------------------------- one run --
C=$T/C
run_shimmy screen "$M" -o "$C" -j 2 --timeout "$TIMEOUT"
if [ "$rc" -eq 1 ] && grep -q "^shimmy: 6 of 19 entries failed$" "$T/err"; then
    ok "screen: exit 1, '6 of 19 entries failed'"
else
    fail "screen: status $rc, stderr:"; sed 's/^/    /' "$T/err" | tail -8
fi
grep -q "^shimmy: crash: the worker crashed" "$T/err" && grep -q "^shimmy: hang: timed out" "$T/err" \
    && ok "screen: each failed entry named on stderr" || fail "screen: failed entries on stderr"
check_campaign "$C" "screen: verdicts of the 13 good entries, messages of the 6 broken ones"
n=$(ls "$C/entries" | wc -l)
stale=$(ls -a "$C/entries" | grep -c '\.tmp' || true)
[ "$n" -eq 19 ] && [ "$stale" -eq 0 ] && ok "screen: 19 entry folders, no temporary left" \
    || fail "screen: $n entry folders, $stale temporaries"
[ -s "$C/entries/shimmy/summary.json" ] && [ -s "$C/entries/shimmy/characteristics.csv" ] \
    && [ -s "$C/entries/shimmy/log.txt" ] && grep -q '"status": "ok"' "$C/entries/shimmy/entry.json" \
    && grep -q "test hook: crash" "$C/entries/crash/log.txt" \
    && ok "screen: entry folder (summary, characteristics, entry.json, log)" \
    || fail "screen: entry folder contents"
"$PYTHON" - "$C/events.csv" "$C/campaign.csv" <<'EOF' && ok "screen: events.csv has every event of campaign.csv" || fail "screen: events.csv"
import csv, sys
ev = list(csv.DictReader(open(sys.argv[1])))
camp = {r["id"]: r for r in csv.DictReader(open(sys.argv[2]))}
want = sum(int(r["events"]) for r in camp.values() if r["status"] == "ok")
ids = {e["id"] for e in ev}
ok = len(ev) == want and all(camp[i]["status"] == "ok" for i in ids) and \
    all(e["verdict"] in ("shimmy", "damped", "forced", "other", "none") for e in ev)
# the decisive event of each entry is one of its events
for i, r in camp.items():
    if r["status"] == "ok" and r["events"] != "0":
        ok = ok and any(e["id"] == i and e["f_hz"] == r["f_hz"] and e["verdict"] == r["verdict"]
                        for e in ev)
sys.exit(0 if ok else 1)
EOF
# the campaign page: one self-contained file
I=$C/index.html
rows=$(grep -c '^<tr class=' "$I")
if [ "$rows" -eq 19 ] && grep -q '<svg' "$I" && grep -q 'onclick="sortBy(this)"' "$I" \
    && grep -q 'href="entries/shimmy/summary.json"' "$I" \
    && ! grep -Eq '(src|href)="(https?:)?//' "$I" && ! grep -q '<link ' "$I"; then
    ok "index.html: 19 rows, inline plot, sortable, links per entry, no external resource"
else
    fail "index.html ($rows rows)"
fi
grep -q 'shimmy</text>\|>shimmy<' "$I" && grep -q 'damped' "$I" && ok "index.html: plot legend by verdict" \
    || fail "index.html: verdict legend"

# ------------------------------------------------------------ resume --
cp "$C/campaign.csv" "$T/first.csv"
entry_stamp "$C" > "$T/stamp1"
run_shimmy screen "$M" -o "$C" -j 2 --timeout "$TIMEOUT"
grep -q "(0 run now, 19 unchanged" "$T/out" && cmp -s "$T/first.csv" "$C/campaign.csv" \
    && entry_stamp "$C" | cmp -s - "$T/stamp1" \
    && ok "resume: a second run does no work, same campaign.csv" \
    || { fail "resume: second run"; cat "$T/out"; }
touch "$D/shimmy.csv"
run_shimmy screen "$M" -o "$C" -j 2 --timeout "$TIMEOUT"
grep -q "(0 run now, 19 unchanged" "$T/out" && ok "resume: touch without a change recomputes nothing (content hash)" \
    || { fail "resume: touch"; cat "$T/out"; }
"$SHIMMY" simulate forced -o "$D/forced.csv" --seed 3 >/dev/null
run_shimmy screen "$M" -o "$C" -j 2 --timeout "$TIMEOUT"
changed=$(entry_stamp "$C" | diff - "$T/stamp1" | grep -c '^<' || true)
if grep -q "(1 run now, 18 unchanged" "$T/out" && [ "$changed" -eq 1 ] \
    && entry_stamp "$C" | diff - "$T/stamp1" | grep -q '^< forced '; then
    ok "resume: a changed recording recomputes only its entry"
else
    fail "resume: changed recording ($changed entries changed)"; cat "$T/out"
fi
cp "$C/campaign.csv" "$T/ref.csv"
expect_error "merge: other settings make every result stale" 1 "19 of 19 entries have no current" \
    screen "$M" -o "$C" --merge --highpass 3
grep -c ',error,"stale result' "$C/campaign.csv" | grep -q '^19$' && ok "merge: stale rows say so" \
    || fail "merge: stale rows"
run_shimmy screen "$M" -o "$C" --merge
cmp -s "$T/ref.csv" "$C/campaign.csv" && ok "merge: the same settings give the campaign back" \
    || fail "merge: same settings"

# ------------------------------------------------ SIGKILL and restart --
C2=$T/C2
"$SHIMMY" screen "$M" -o "$C2" -j 1 --timeout "$TIMEOUT" >/dev/null 2>&1 &
pid=$!
i=0
while [ "$i" -lt 600 ] && [ "$(ls "$C2/entries" 2>/dev/null | wc -l)" -lt 4 ]; do
    sleep 0.05; i=$((i + 1))
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
partial=$(ls "$C2/entries" | wc -l)
complete=0
for d in "$C2"/entries/*/; do [ -s "$d/entry.json" ] && complete=$((complete + 1)); done
[ "$partial" -ge 4 ] && [ "$partial" -lt 19 ] && [ "$complete" -eq "$partial" ] && [ ! -e "$C2/campaign.csv" ] \
    && ok "SIGKILL: $partial entries, each complete, no campaign.csv yet" \
    || fail "SIGKILL: $partial entries, $complete complete"
run_shimmy screen "$M" -o "$C2" -j 2 --timeout "$TIMEOUT"
stale=$(ls -a "$C2/entries" | grep -c '\.tmp' || true)
grep -q "unchanged since an earlier run" "$T/out" && ! grep -q "(19 run now" "$T/out" \
    && cmp -s "$T/ref.csv" "$C2/campaign.csv" && [ "$stale" -eq 0 ] \
    && ok "SIGKILL: the restart finishes with the same campaign.csv as one run" \
    || { fail "SIGKILL: restart"; cat "$T/out"; diff "$T/ref.csv" "$C2/campaign.csv" | head -5; }

# ------------------------------------------------------------ shards --
C3=$T/C3
for k in 0 1 2; do
    run_shimmy screen "$M" -o "$C3" --shard $k/3 -j 1 --timeout "$TIMEOUT"
    [ "$rc" -le 1 ] && grep -q "(this shard)" "$T/out" || fail "shard $k/3 (status $rc)"
done
[ ! -e "$C3/campaign.csv" ] && ok "shards: no tables before the merge" || fail "shards wrote tables"
run_shimmy screen "$M" -o "$C3" --merge
[ "$rc" -eq 1 ] && cmp -s "$T/ref.csv" "$C3/campaign.csv" && cmp -s "$C/events.csv" "$C3/events.csv" \
    && ok "shards: 3 shards merged equal one run (campaign.csv, events.csv)" \
    || { fail "shards: merge (status $rc)"; diff "$T/ref.csv" "$C3/campaign.csv" | head -5; }
C5=$T/C5
run_shimmy screen "$M" -o "$C5" --shard 1/4 -j 2 --timeout "$TIMEOUT"
expect_error "merge: entries of shards not run yet are errors" 1 "have no current result" \
    screen "$M" -o "$C5" --merge
grep -q '^shimmy,.*,error,"no result: not screened yet' "$C5/campaign.csv" \
    && ok "merge: a missing entry says it was not screened" || fail "merge: missing entry row"
if command -v parallel >/dev/null 2>&1; then
    C4=$T/C4
    parallel -j 2 "$SHIMMY" screen "$M" -o "$C4" -j 1 --timeout "$TIMEOUT" --shard {}/4 \
        ::: 0 1 2 3 >/dev/null 2>"$T/par.err"
    run_shimmy screen "$M" -o "$C4" --merge
    cmp -s "$T/ref.csv" "$C4/campaign.csv" && ok "GNU parallel: 4 shards merged equal one run" \
        || { fail "GNU parallel"; head -5 "$T/par.err"; }
else
    fail "GNU parallel: 'parallel' is not installed (make deps installs it)"
fi

# ------------------------------------------------- the model column --
# Without --report the manifest's model gives the gear model's stability at
# each event's median speed. Oracle: `shimmy stability MODEL --speed V` at the
# speed events.csv states. table_3_1 is stable there (threshold V* = 149);
# fast.ini is table_3_1 with R_ref = 0.25 m (F_ref 125 N keeps eq. 1.1), the
# same gear at a quarter of the speed, so unstable at the events' speeds.
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
MODEL=$ROOT/models/table_3_1.ini
sed -e 's/^reference_length = 1$/reference_length = 0.25/' \
    -e 's/^reference_force = 500$/reference_force = 125/' "$MODEL" > "$D/fast.ini"
printf '[model]\ntype = twin_wheel_gear\nspeed_of_light = 3\n' > "$D/bad.ini"
P=$T/predict.csv
{
    echo "id,recording,gear,model"
    echo "shimmy,data/shimmy.csv,data/shimmy.gear,$MODEL"
    echo "damped,data/damped.csv,data/damped.gear,data/fast.ini"
    echo "flight228,data/flight228.csv,data/flight228.gear,"
    echo "quiet,data/quiet.csv,data/quiet.gear,data/fast.ini"
    echo "badmodel,data/shimmy.csv,data/shimmy.gear,data/bad.ini"
} > "$P"
run_shimmy screen "$P" -o "$T/CP" -j 2
[ "$rc" -eq 1 ] && grep -q '^badmodel,.*,error,.*bad\.ini:3: .*speed_of_light' "$T/CP/campaign.csv" \
    && ok "model column: an unreadable model file is its entry's error (file:line)" \
    || { fail "model column: bad model (status $rc)"; grep '^badmodel' "$T/CP/campaign.csv"; }
"$PYTHON" - "$T/CP" "$SHIMMY" "$MODEL" "$D/fast.ini" <<'EOF'
import csv, json, subprocess, sys
d, shimmy, slow, fast = sys.argv[1:5]
camp = {r["id"]: r for r in csv.DictReader(open(d + "/campaign.csv"))}
evs = list(csv.DictReader(open(d + "/events.csv")))
pcols = ["predicted_stable", "predicted_f_hz", "predicted_damping_ratio",
         "predicted_max_real_per_s"]
bad = []
def close(a, b):
    return a != "" and abs(float(a) - b) <= 1e-9 * max(1.0, abs(b))
# the oracle: the least damped oscillatory mode and the largest real part
def stability(model, v_star):
    out = subprocess.run([shimmy, "stability", model, "--speed", repr(v_star), "-o", "-"],
                         capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(out.splitlines()))
    osc = [r for r in rows if float(r["imag_rad_per_s"]) > 0]
    least = min(osc, key=lambda r: float(r["damping_ratio"]))
    return (max(float(r["real_per_s"]) for r in rows), float(least["freq_hz"]),
            float(least["damping_ratio"]))
checked = 0
for e in evs:
    i = e["id"]
    if i == "flight228":
        if any(e[c] for c in pcols):
            bad.append("%s: predicted columns without a model" % i)
        continue
    model, scale = (slow, 1.0) if i == "shimmy" else (fast, 0.25)
    mx, f, z = stability(model, float(e["v_mps"]) / scale)
    checked += 1
    if not (close(e["predicted_f_hz"], f) and close(e["predicted_damping_ratio"], z)
            and close(e["predicted_max_real_per_s"], mx)
            and e["predicted_stable"] == ("no" if mx > 0 else "yes")):
        bad.append("%s event %s: %s, stability says max_re %g, f %g, damping %g"
                   % (i, e["event"], [e[c] for c in pcols], mx, f, z))
if checked < 2:
    bad.append("%d events with a model checked, expected >= 2" % checked)
for i, st in (("shimmy", "yes"), ("damped", "no")):
    r = camp[i]
    ev = [e for e in evs if e["id"] == i and e["f_hz"] == r["f_hz"]]
    if r["predicted_stable"] != st or not ev or any(r[c] != ev[0][c] for c in pcols):
        bad.append("%s: campaign.csv %s (expected %s, the decisive event's)"
                   % (i, [r[c] for c in pcols], st))
q = camp["quiet"]
if q["status"] != "ok" or q["verdict"] != "none" or any(q[c] for c in pcols):
    bad.append("quiet: no event, so no prediction: %s" % [q[c] for c in pcols])
if any(camp["flight228"][c] for c in pcols):
    bad.append("flight228: predicted columns without a model")
s = json.load(open(d + "/entries/damped/summary.json"))
p = s.get("prediction", {})
if p.get("model") != "data/fast.ini" or len(p.get("events", [])) != len(s["events"]) \
        or p["events"][0]["stable"] is not False or not p["events"][0]["modes"]:
    bad.append("damped: summary.json prediction %s" % p.get("model"))
if "prediction" in json.load(open(d + "/entries/flight228/summary.json")):
    bad.append("flight228: a prediction without a model")
for b in bad:
    print("    " + b)
sys.exit(1 if bad else 0)
EOF
[ $? -eq 0 ] && ok "model column: predicted_* in campaign.csv, events.csv and summary.json equal shimmy stability at each event's speed" \
    || fail "model column: predicted columns"
grep -q '>model f (Hz)</th>' "$T/CP/index.html" && grep -q '>unstable</td>' "$T/CP/index.html" \
    && grep -q '>stable</td>' "$T/CP/index.html" \
    && ok "model column: index.html shows the model's stability per entry" \
    || fail "model column: index.html"
# the model file's content is in the key: changing it recomputes the two
# entries that name it, nothing else
echo "# changed" >> "$D/fast.ini"
run_shimmy screen "$P" -o "$T/CP" -j 2
grep -q "(2 run now, 3 unchanged" "$T/out" \
    && ok "model column: a changed model file recomputes only the entries that name it" \
    || { fail "model column: changed model file"; cat "$T/out"; }

# ----------------------------------------------------------- --report --
R=$T/report.csv
printf 'id,recording,gear,model\nshimmy,data/shimmy.csv,data/shimmy.gear,%s\ndamped,data/damped.csv,data/damped.gear,data/fast.ini\n' "$MODEL" > "$R"
run_shimmy screen "$R" -o "$T/CR" --report -j 2
[ "$rc" -eq 0 ] && [ -s "$T/CR/entries/shimmy/report/report.html" ] && [ -s "$T/CR/entries/shimmy/report/report.pdf" ] \
    && [ -s "$T/CR/entries/shimmy/summary.json" ] \
    && grep -q 'href="entries/shimmy/report/report.html"' "$T/CR/index.html" \
    && grep -q '^shimmy,data/shimmy.csv,ok,,shimmy,' "$T/CR/campaign.csv" \
    && grep -qi 'predicted against measured' "$T/CR/entries/shimmy/report/report.html" \
    && ok "--report: the investigation report per entry (with the model column's gear model), linked from index.html" \
    || { fail "--report (status $rc)"; tail -3 "$T/err"; }
# the entry's report is what `shimmy analyse` writes for the same inputs, and
# the entry's summary comes from the same investigation
"$SHIMMY" analyse "$D/damped.csv" --gear "$D/damped.gear" --model "$D/fast.ini" -o "$T/A" >/dev/null 2>&1 \
    || fail "analyse damped"
"$PYTHON" - "$T/A/summary.json" "$T/CR/entries/damped/report/summary.json" \
    "$T/CR/entries/damped/summary.json" <<'EOF'
import json, sys
a, r, s = (json.load(open(f)) for f in sys.argv[1:4])
bad = []
if not (a["verdict"] == r["verdict"] == s["verdict"] == "damped" and a["events"]):
    bad.append("verdicts %s / %s / %s" % (a["verdict"], r["verdict"], s["verdict"]))
if a["events"] != r["events"] or r["events"] != s["events"]:
    bad.append("events differ")
if a["windows"] != r["windows"] or a["landing"] != r["landing"]:
    bad.append("windows or landing differ")
if r["report"]["figures"] != a["report"]["figures"]:
    bad.append("figures %s against %s" % (r["report"]["figures"], a["report"]["figures"]))
if r["provenance"]["recording_sha256"] != a["provenance"]["recording_sha256"]:
    bad.append("recording hash")
for b in bad:
    print("    " + b)
sys.exit(1 if bad else 0)
EOF
[ $? -eq 0 ] && ok "--report: the entry's report has the verdict and events of shimmy analyse, and its summary is the same investigation" \
    || fail "--report: entry report against shimmy analyse"
grep -q "Predicted against measured" "$T/CR/entries/damped/report/report.html" \
    && ! ls -a "$T/CR/entries/damped" | grep -q '\.tmp' \
    && ok "--report: the model's table in the report, no temporary left in the entry" \
    || fail "--report: report contents"

# ------------------------------------------------- out of memory hook --
printf 'id,recording,gear\noom,data/shimmy.csv,data/shimmy.gear\n' > "$T/oom.csv"
SHIMMY_SCREEN_FAULT=oom:oom run_shimmy screen "$T/oom.csv" -o "$T/CO" --memory 300 -j 1
# (a sanitised build's allocator reports out-of-memory itself and exits 1)
grep -Eq '^oom,.*,error,.*(out of memory|signal|out-of-memory|AddressSanitizer)' "$T/CO/campaign.csv" 2>/dev/null && [ "$rc" -eq 1 ] \
    && ok "--memory: a worker running out of memory is its entry's error" \
    || { fail "--memory (status $rc)"; cat "$T/CO/campaign.csv" 2>/dev/null; }

# ----------------------------------------------------- bad invocations --
expect_error "usage: shard K >= N" 2 "--shard: '3/3' is not K/N" screen "$M" -o "$T/X" --shard 3/3
expect_error "usage: --merge with --shard" 2 "without --shard" screen "$M" -o "$T/X" --merge --shard 0/2
expect_error "usage: -j 0" 2 "-j: 0: must be in \\[1, 1024\\]" screen "$M" -o "$T/X" -j 0
expect_error "usage: no -o" 2 "expected -o CAMPAIGN_DIR" screen "$M"
printf 'id,recording,gear\na,x.csv,x.gear\nb,y.csv,y.gear\na,z.csv,z.gear\n' > "$T/dup.csv"
expect_error "manifest: repeated id names both lines" 1 "dup.csv:4: id 'a' repeats line 2" \
    screen "$T/dup.csv" -o "$T/X"
printf 'id,recording,gear,speed\na,x.csv,x.gear,3\n' > "$T/col.csv"
expect_error "manifest: unknown column" 1 "col.csv:1: column 4: unknown column 'speed'" \
    screen "$T/col.csv" -o "$T/X"
printf 'id,recording\na,x.csv\n' > "$T/nogear.csv"
expect_error "manifest: missing gear column" 1 "no 'gear' column" screen "$T/nogear.csv" -o "$T/X"
printf 'id,recording,gear\n../up,x.csv,x.gear\n' > "$T/badid.csv"
expect_error "manifest: id not a folder name" 1 "badid.csv:2: id '../up' is not usable" \
    screen "$T/badid.csv" -o "$T/X"
printf 'id,recording,gear\na,x.csv\n' > "$T/cells.csv"
expect_error "manifest: wrong number of cells" 1 "cells.csv:2: 2 cells, the header has 3" \
    screen "$T/cells.csv" -o "$T/X"
expect_error "manifest: missing file" 1 "nothing.csv: cannot open" screen "$T/nothing.csv" -o "$T/X"
e2e_finish

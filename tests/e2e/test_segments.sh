# test_segments.sh - `shimmy identify --segment S` end to end: a recording
# analysed whole (--segment 0) and in segments gives the same verdict, events
# and characteristics table (tests/e2e/check_segments.py states what is
# compared and the tolerances, with the differences measured): flight228 as
# CSV and MAT v5 in 10 s segments, with --from/--to, and seven copies of its
# event end to end (45.5 s: the boundaries at 24.5, 44.5 and 54.5 s run
# through events and are moved to quiet seconds); the summary records the
# segments; bad --segment values are
# usage errors with the option table's message. The several-minute synthetic
# records, an event merged across a boundary, gaps and a record barely
# longer than one segment are in tests/identify/test_segmented.c.
. tests/e2e/lib.sh

T=$E2E_TMP
G=testdata/flight228.gear

# ---- usage errors (exit 2): the row's range and unit
expect_error "identify --segment -1: the table's range" 2 \
    "--segment: -1 s: must be in \\[0, 604800\\]" \
    identify r.csv --gear g.gear -o c.csv --segment -1
expect_error "identify --segment 1e9: the table's range" 2 \
    "--segment: 1e9 s: must be in \\[0, 604800\\]" \
    identify r.csv --gear g.gear -o c.csv --segment 1e9
expect_error "identify --segment x: not a number" 2 "--segment: 'x' is not a number" \
    identify r.csv --gear g.gear -o c.csv --segment x
expect_error "identify --segment 5: 0 or at least 10 s" 2 \
    "--segment: 5 s: must be 0 \\(the whole record\\) or at least 10 s" \
    identify r.csv --gear g.gear -o c.csv --segment 5
expect_stdout "identify --help documents --segment" "--segment S" identify --help

# ---- whole against segments
# compare NAME SEGMENT_S INPUT [ARGS...]
compare() {
    name=$1 seg=$2 in=$3
    shift 3
    if ! "$SHIMMY" identify "$in" --gear "$G" -o "$T/w.csv" --json "$T/w.json" --segment 0 \
        "$@" >"$T/w.out" 2>"$T/err" ||
        ! "$SHIMMY" identify "$in" --gear "$G" -o "$T/s.csv" --json "$T/s.json" \
            --segment "$seg" "$@" >"$T/s.out" 2>"$T/err"; then
        fail "$name: identify failed"; sed 's/^/    /' "$T/err" | head -3; return
    fi
    if "$PYTHON" tests/e2e/check_segments.py "$T/w.csv" "$T/w.json" "$T/s.csv" "$T/s.json" \
        "$seg" >"$T/check" 2>&1; then
        ok "$name: $(cat "$T/check")"
    else
        fail "$name"; sed 's/^/    /' "$T/check" | head -12
    fi
    # stdout: the same events and verdict lines
    if grep -E '^(event|verdict)' "$T/w.out" >"$T/w.ev" &&
        grep -E '^(event|verdict)' "$T/s.out" >"$T/s.ev" && cmp -s "$T/w.ev" "$T/s.ev"; then
        ok "$name: the same event and verdict lines"
    else
        fail "$name: event and verdict lines differ"; diff "$T/w.ev" "$T/s.ev" | head -6
    fi
}

compare "flight228 CSV, 10 s segments" 10 testdata/flight228.csv
G=testdata/flight228_v5.gear
compare "flight228 MAT v5, 10 s segments" 10 testdata/flight228_v5.mat
G=testdata/flight228.gear
compare "flight228 --from 3 --to 24, 10 s segments" 10 testdata/flight228.csv --from 3 --to 24
"$PYTHON" tests/e2e/make_many_events.py 7 14.5 21 "$T/many.csv"
compare "7 copies of flight228's event (45.5 s), 10 s segments" 10 "$T/many.csv"
if "$PYTHON" - "$T/s.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
sg = s["settings"]["segments"]
assert sg["segmented"] and sg["n_segments"] == 5 and sg["f_dom_from"] == "first_pass", sg
assert 5 < sg["pad_s"] < 6, sg
assert len(s["events"]) == 7, len(s["events"])
# the boundaries at 24.5, 44.5 and 54.5 s run through events: moved to quiet seconds
assert sg["n_boundaries_moved"] == 3, sg
PY
then ok "7 copies: 5 segments in the summary, 3 boundaries moved out of events"
else fail "7 copies: the summary's segments and events"; fi

# the automatic choice: a short record is analysed whole
run_shimmy identify testdata/flight228.csv --gear "$G" -o "$T/a.csv" --json "$T/a.json"
if [ "$rc" -eq 0 ] && "$PYTHON" -c "
import json, sys
sg = json.load(open(sys.argv[1]))['settings']['segments']
assert not sg['segmented'] and sg['n_segments'] == 1, sg" "$T/a.json"; then
    ok "identify without --segment: a short record whole"
else fail "identify without --segment (status $rc)"; fi

e2e_finish

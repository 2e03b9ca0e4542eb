# test_analyse_interrupt.sh - `shimmy analyse` interrupted: SIGTERM and
# SIGINT leave no temporary directory and OUTDIR as it was; SIGKILL leaves
# the temporary directory, which the next run removes; an interrupted
# --force leaves the old OUTDIR whole (never half old, half new).
. tests/e2e/lib.sh

T=$E2E_TMP
F228="testdata/flight228.csv --gear testdata/flight228.gear"

tmps() { find "$T" -maxdepth 1 -name ".$1.tmp*" | wc -l; }

# start_and_kill NAME SIGNAL ARGS...: starts analyse with ARGS in the
# background, waits until its temporary directory beside $T/NAME exists and
# the run is under way, sends SIGNAL; $killed_rc: its exit status (128 + n)
start_and_kill() {
    name=$1; sig=$2; shift 2
    # a background job starts with SIGINT ignored (POSIX sh): env resets it,
    # as an interactive shell's foreground job would have it
    env --default-signal=INT "$SHIMMY" analyse "$@" >"$T/kill.out" 2>"$T/kill.err" &
    pid=$!
    i=0
    while [ "$(tmps "$name")" -eq 0 ] && [ $i -lt 200 ]; do sleep 0.02; i=$((i + 1)); done
    sleep 0.3
    kill -s "$sig" $pid
    wait $pid 2>/dev/null
    killed_rc=$?
}

# shellcheck disable=SC2086
start_and_kill term TERM $F228 -o "$T/term"
if [ "$killed_rc" -eq 143 ] && [ ! -e "$T/term" ] && [ "$(tmps term)" -eq 0 ]; then
    ok "analyse: SIGTERM leaves no OUTDIR and no temporary directory"
else fail "analyse: SIGTERM (status $killed_rc, $(tmps term) temporaries)"; ls -la "$T"; fi

# shellcheck disable=SC2086
start_and_kill int INT $F228 -o "$T/int"
if [ "$killed_rc" -eq 130 ] && [ ! -e "$T/int" ] && [ "$(tmps int)" -eq 0 ]; then
    ok "analyse: SIGINT (Ctrl-C) leaves no OUTDIR and no temporary directory"
else fail "analyse: SIGINT (status $killed_rc, $(tmps int) temporaries)"; fi

# SIGKILL cannot be caught: the temporary directory stays, the next run for
# the same OUTDIR removes it (its lock is free: the run that held it is gone)
# shellcheck disable=SC2086
start_and_kill kill KILL $F228 -o "$T/kill"
left=$(tmps kill)
# shellcheck disable=SC2086
run_shimmy analyse $F228 -o "$T/kill"
if [ "$left" -eq 1 ] && [ "$rc" -eq 0 ] && [ "$(tmps kill)" -eq 0 ] &&
    [ -f "$T/kill/report.html" ] && [ -f "$T/kill/summary.json" ]; then
    ok "analyse: SIGKILL mid-run, then a rerun removes the stale temporary directory"
else fail "analyse: SIGKILL then rerun ($left left by the kill, rerun $rc, $(tmps kill) now)"; fi

# an interrupted --force: the old OUTDIR stays whole
echo "notes of the earlier run" >"$T/kill/notes.txt"
old_sum=$(md5sum <"$T/kill/summary.json")
old_n=$(find "$T/kill" -type f | wc -l)
for sig in TERM KILL; do
    # shellcheck disable=SC2086
    start_and_kill kill $sig $F228 -o "$T/kill" --force
    if [ -f "$T/kill/notes.txt" ] && [ "$(md5sum <"$T/kill/summary.json")" = "$old_sum" ] &&
        [ "$(find "$T/kill" -type f | wc -l)" -eq "$old_n" ]; then
        ok "analyse --force interrupted by SIG$sig: the old OUTDIR is whole"
    else fail "analyse --force interrupted by SIG$sig: OUTDIR changed"; fi
done
# shellcheck disable=SC2086
run_shimmy analyse $F228 -o "$T/kill" --force
if [ "$rc" -eq 0 ] && [ ! -e "$T/kill/notes.txt" ] && [ "$(tmps kill)" -eq 0 ] &&
    [ -z "$(find "$T" -maxdepth 1 -name '.kill*')" ]; then
    ok "analyse --force after the interruptions: new OUTDIR, nothing left beside it"
else fail "analyse --force after the interruptions (status $rc, $(tmps kill) temporaries)"; fi

e2e_finish

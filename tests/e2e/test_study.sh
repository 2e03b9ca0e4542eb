# test_study.sh - smoke run of the study programs of tests/identify/study/
# (the measurements behind identify/NOTES.md; built by `make tests`): each
# runs on flight228 and prints what the notes quote.
. tests/e2e/lib.sh

: "${BUILD:=build}"
T=$E2E_TMP
if "$BUILD/study/motion_edges" 0.5 1 0 >"$T/edges" 2>"$T/err" &&
    grep -Eq '^fc 0\.5 cut 0\.00: <=0\.40: [0-9.]+%/[0-9.]+\([0-9]+\)' "$T/edges"; then
    ok "motion_edges: worst error against the distance from a segment edge"
else
    fail "motion_edges"; sed 's/^/    /' "$T/edges" "$T/err" | head -5
fi
if "$BUILD/study/dump_accel" flight228 0 0 >"$T/accel.csv" 2>"$T/err" &&
    head -1 "$T/accel.csv" | grep -q '^t,ay,yaw,roll,flag,y_axle,y_c,psi,phi,yac,jdy$' &&
    [ "$(wc -l <"$T/accel.csv")" -gt 10000 ]; then
    ok "dump_accel: the solved accelerations of flight228 as CSV"
else
    fail "dump_accel"; sed 's/^/    /' "$T/err" | head -5
fi
if "$PYTHON" tests/identify/study/edge_padding.py "$T/accel.csv" >"$T/pad" 2>"$T/err" &&
    grep -q 'worst on 16-17.6 s: amp' "$T/pad"; then
    ok "edge_padding.py reads dump_accel's output"
else
    fail "edge_padding.py"; sed 's/^/    /' "$T/err" | head -5
fi
[ "$e2e_failures" -eq 0 ]

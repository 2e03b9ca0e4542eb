#!/bin/sh
# bench_screen.sh - `shimmy screen`: the speed-up of -j 2 over -j 1 on a
# 40-entry campaign, and a 1000-entry synthetic campaign (12 short MAT v5
# recordings of every scenario, seeds 0 and 1, listed over and over) with
# throughput (recordings per second per core), the workers' peak memory and
# the screening process's own peak, and the cost of a resume that does no
# work (hashing every input).
# Environment: SHIMMY (binary), BUILD (build folder), PYTHON; SCREEN_BENCH_N
# (entries of the big campaign, default 1000).
set -u
SHIMMY=${SHIMMY:-build/shimmy}
BUILD=${BUILD:-build}
PYTHON=${PYTHON:-/usr/bin/python3}
N=${SCREEN_BENCH_N:-1000}
W=$BUILD/bench/screen
rm -rf "$W"
mkdir -p "$W/data"
for s in flight228 shimmy damped forced quiet roll; do
    for seed in 0 1; do
        "$SHIMMY" simulate $s -o "$W/data/${s}_$seed.mat" --seed $seed >/dev/null \
            || { echo "FAIL: simulate $s"; exit 1; }
    done
done
manifest() { # manifest N FILE
    "$PYTHON" - "$1" "$2" <<'EOF'
import sys
n, path = int(sys.argv[1]), sys.argv[2]
names = ["%s_%d" % (s, k) for s in ("flight228", "shimmy", "damped", "forced", "quiet", "roll")
         for k in (0, 1)]
with open(path, "w") as f:
    f.write("id,recording,gear\n")
    for i in range(n):
        b = names[i % len(names)]
        f.write("e%04d,data/%s.mat,data/%s.gear\n" % (i, b, b))
EOF
}
manifest 40 "$W/m40.csv"
manifest "$N" "$W/big.csv"
cores=$(nproc)
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }

t0=$(date +%s.%N)
"$SHIMMY" screen "$W/m40.csv" -o "$W/j1" -j 1 >/dev/null || { echo "FAIL: -j 1"; exit 1; }
t1=$(date +%s.%N)
"$SHIMMY" screen "$W/m40.csv" -o "$W/j2" -j 2 >/dev/null || { echo "FAIL: -j 2"; exit 1; }
t2=$(date +%s.%N)
a=$(secs "$t0" "$t1")
b=$(secs "$t1" "$t2")
cmp -s "$W/j1/campaign.csv" "$W/j2/campaign.csv" || echo "FAIL: -j 1 and -j 2 differ"
echo "screen 40 entries: -j 1 $a s, -j 2 $b s: speed-up $(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.2f", a / b }')x (goal >= 1.5x on $cores cores; load average now: $(cut -d' ' -f1-3 /proc/loadavg), other work on the machine lowers it)"

t0=$(date +%s.%N)
/usr/bin/time -f "%M" -o "$W/rss" "$SHIMMY" screen "$W/big.csv" -o "$W/big" -j "$cores" >/dev/null \
    || { echo "FAIL: $N-entry campaign"; exit 1; }
t1=$(date +%s.%N)
t=$(secs "$t0" "$t1")
/usr/bin/time -f "%M" -o "$W/rss2" "$SHIMMY" screen "$W/big.csv" -o "$W/big" -j "$cores" >"$W/again.out" \
    || { echo "FAIL: resume"; exit 1; }
t2=$(date +%s.%N)
"$PYTHON" - "$W/big" "$N" "$t" "$cores" "$(cat "$W/rss")" "$(secs "$t1" "$t2")" "$(cat "$W/rss2")" <<'EOF'
import csv, glob, json, sys
d, n, wall, cores, rss, again, rss2 = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), \
    int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7])
rows = list(csv.DictReader(open(d + "/campaign.csv")))
ok = sum(r["status"] == "ok" for r in rows)
ent = [json.load(open(f)) for f in glob.glob(d + "/entries/*/entry.json")]
peak = max(e["max_rss_kb"] for e in ent)
cpu = sum(e["cpu_s"] for e in ent) / len(ent)
el = sum(e["elapsed_s"] for e in ent) / len(ent)
print("screen %d entries (MAT v5, 7-15 s at 1-2 kHz each) on %d cores: %.1f s, "
      "%.2f recordings/s, %.2f recordings/s per core; %d ok" % (n, cores, wall, n / wall,
                                                                n / wall / cores, ok))
print("  per entry: %.3f s wall, %.3f s CPU in its worker; peak worker RSS %.1f MB; "
      "the screening process itself: peak RSS %.1f MB" % (el, cpu, peak / 1024, rss / 1024))
print("  resume with nothing to do (SHA-256 of every input, %d entries): %.2f s, peak RSS %.1f MB"
      % (n, again, rss2 / 1024))
if ok != n:
    print("FAIL: %d of %d entries not ok" % (n - ok, n))
    sys.exit(1)
EOF

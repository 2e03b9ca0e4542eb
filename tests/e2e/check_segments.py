"""check_segments.py WHOLE.csv WHOLE.json SEG.csv SEG.json [SEGMENT_S] - a
recording analysed whole and in segments (`shimmy identify --segment`) gives
the same result: the same verdict, the same events (count, verdicts, start
and end within one hop), the same characteristics table (the same windows,
start times within 1e-6 s, the same usable/present/event columns), and
the event windows' f, growth, eta, xi equal within the tolerances below
(5e-5 relative, 5e-3 deg for xi). Measured: on the 300 s benchmark record
with 31 s and 60 s segments below 2e-8 relative (the CSV's 10 digits); on
seven copies of flight228's event end to end with 10 s segments (the
lateral channel clipped in every copy) up to 4.6e-7 (eta), 9.4e-7 (growth),
5.7e-5 deg (xi), and with the boundaries through three events (not moved to
quiet seconds) up to 4.8e-6 (eta), 1.9e-6 (f), 3.9e-4 deg (xi): where a
valid stretch of the motion is cut by a segment's load boundary its bias
and drift are fitted on the part loaded, and the difference shows at the
stretch's other end too (a pad twice as long does not change it). With SEGMENT_S the summary must record segments of that
length. Exit status 0 when everything holds, 1 otherwise (each failure
printed)."""
import csv
import json
import math
import sys

TOL = {"f_hz": 5e-5, "growth_per_s": 5e-5, "eta_m": 5e-5, "xi_deg": 5e-3}  # relative
# (xi in deg: absolute)
COLS_EXACT = ["usable", "present", "event", "fit_ok", "reason"]

whole_csv, whole_json, seg_csv, seg_json = sys.argv[1:5]
seg_s = float(sys.argv[5]) if len(sys.argv) > 5 else None
bad = []

def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))

W, S = rows(whole_csv), rows(seg_csv)
jw, js = json.load(open(whole_json)), json.load(open(seg_json))
if jw["verdict"] != js["verdict"]:
    bad.append("verdict %s whole, %s in segments" % (jw["verdict"], js["verdict"]))
if len(W) != len(S):
    bad.append("%d windows whole, %d in segments" % (len(W), len(S)))
worst = {}
for a, b in zip(W, S):
    t = float(a["t_start_s"])
    if abs(t - float(b["t_start_s"])) > 1e-6:
        bad.append("window at %s s: starts at %s s in segments" % (a["t_start_s"], b["t_start_s"]))
        break
    for c in COLS_EXACT:
        x, y = a.get(c), b.get(c)
        if c == "reason" and a["usable"] == "0":
            # an unusable window next to a gap: the whole record bridges the
            # ground speed across it, a segment ends there (no_speed)
            x, y = (v.replace("+no_speed", "").replace("no_speed+", "") for v in (x, y))
        if x != y:
            bad.append("window at %s s: %s %r whole, %r in segments" % (a["t_start_s"], c, a[c], b[c]))
    if a.get("event", "") == "":
        continue
    for c, tol in TOL.items():
        if a[c] == "" and b[c] == "":
            continue
        if a[c] == "" or b[c] == "":
            bad.append("event window at %s s: %s %r whole, %r in segments" % (a["t_start_s"], c, a[c], b[c]))
            continue
        x, y = float(a[c]), float(b[c])
        d = abs(x - y) if c == "xi_deg" else abs(x - y) / max(abs(x), 1e-12)
        worst[c] = max(worst.get(c, 0.0), d)
        if d > tol:
            bad.append("event window at %s s: %s %g whole, %g in segments (difference %.3g > %g)"
                       % (a["t_start_s"], c, x, y, d, tol))
ew, es = jw["events"], js["events"]
hop = jw["windows"]["hop_s"] if "hop_s" in jw.get("windows", {}) else None
if hop is None:
    hop = float(W[1]["t_start_s"]) - float(W[0]["t_start_s"]) if len(W) > 1 else 0.0
if len(ew) != len(es):
    bad.append("%d events whole, %d in segments" % (len(ew), len(es)))
for i, (a, b) in enumerate(zip(ew, es)):
    for k in ("t_start_s", "t_end_s"):
        if abs(a[k] - b[k]) > hop + 1e-9:
            bad.append("event %d: %s %.4f whole, %.4f in segments (hop %.4f s)" % (i + 1, k, a[k], b[k], hop))
    if a["verdict"] != b["verdict"]:
        bad.append("event %d: verdict %s whole, %s in segments" % (i + 1, a["verdict"], b["verdict"]))
sg = js["settings"].get("segments", {})
if seg_s is not None:
    if not sg.get("segmented") or abs(sg.get("segment_s", 0) - seg_s) > 1e-9 or sg.get("n_segments", 0) < 2:
        bad.append("settings.segments %r: expected segments of %g s" % (sg, seg_s))
print("windows %d, events %d, verdict %s; largest differences of the event windows: %s"
      % (len(S), len(es), js["verdict"],
         ", ".join("%s %.2g" % (k, v) for k, v in sorted(worst.items())) or "none"))
for b in bad[:20]:
    print("  " + b)
sys.exit(1 if bad else 0)

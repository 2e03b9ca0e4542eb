"""check_identify.py - checks what `shimmy identify` wrote (characteristics
table CSV and JSON summary) against the truth files of synthetic recordings
(testdata/README.md). Used by tests/e2e/test_identify.sh.

    check_identify.py SCHEMA CASES REPORT

CASES: one case a line, "LABEL CHAR.csv SUMMARY.json TRUTH.json [RECORDING.csv]
[fig611]" (whitespace separated). RECORDING, when given for a recording with
a clipped channel, lets the check find the clipped samples themselves.
"fig611" adds the section 6.1 checks (thesis figure 6.11) on flight228.

Targets (issue 6), per case:
- every window of the event's interior (entirely within [interior_start,
  interior_end], before the clip when a channel clips, true yaw amplitude
  at both ends at least twice the presence threshold of the summary) is
  usable, present and in the main event, with |f - f_true(t_mid)| < 1 %,
  |lambda - lambda_true(t_mid)| < 2 %, |eta - eta_true| < 5 %,
  |xi - xi_true| < 3 deg (f_true, lambda_true interpolated linearly in
  the truth table, sampled every 0.05 s: interpolation error < 0.02 %);
- the main event's growth within 25 % of the truth and of its sign
  (0.1 1/s absolute when the truth is 0);
- the recording's verdict is the scenario's expected verdict;
- the summary validates against SCHEMA;
- a clipped channel: every window holding a clipped sample (found in the
  recording, CSV or MAT v5) is marked (usable 0, reason lateral_invalid)
  and gives no eta or xi; since issue 13 such a window is fitted on the yaw
  alone and may lie inside an event that spans the clipped stretch (it was
  "in no event" before).
Prints one line per case in the format of lib.sh ("[       OK ] ...",
"[  FAILED  ] ...") and writes the worst errors per scenario to REPORT.
Exit status 0 when every case passed.
"""
import json
import math
import sys

import numpy as np
import pandas as pd
import jsonschema

F_TOL, LAMBDA_TOL, ETA_TOL, XI_TOL, GROWTH_TOL, GROWTH_ABS = 0.01, 0.02, 0.05, 3.0, 0.25, 0.1


class Failure(Exception):
    pass


def need(cond, msg):
    if not cond:
        raise Failure(msg)


def wrap180(d):
    return (d + 180.0) % 360.0 - 180.0


def clipped_times(recording, clip):
    """Times of the samples of the clipped channel at the clip level, from
    the recording (CSV, or MAT v5 as `shimmy simulate` writes it)."""
    if recording.endswith(".mat"):
        import scipy.io
        m = scipy.io.loadmat(recording, squeeze_me=True)
        t = np.asarray(m["time"], float).ravel()
        x = np.asarray(m[clip["channel"]], float).ravel()
    else:
        d = pd.read_csv(recording, comment="#")
        tcol = [c for c in d.columns if c.startswith("time")][0]
        ccol = [c for c in d.columns if c.split(" ")[0] == clip["channel"]][0]
        x = d[ccol].to_numpy(float)
        t = d[tcol].to_numpy(float)
    at = np.abs(x) >= clip["level"] * (1 - 1e-9)
    return t[at & np.isfinite(x)]


def check_case(validator, label, char_path, summary_path, truth_path, recording, fig611, worst):
    ch = pd.read_csv(char_path)
    with open(summary_path, encoding="utf-8") as f:
        sm = json.load(f)
    with open(truth_path, encoding="utf-8") as f:
        tr = json.load(f)
    errors = sorted(validator.iter_errors(sm), key=lambda e: list(e.path))
    need(not errors, "summary does not validate: %s" % (errors[0].message if errors else ""))
    scen = tr["scenario"]
    w = worst.setdefault(scen, {"cases": 0, "windows": 0, "f": 0.0, "lambda": 0.0,
                                "eta": 0.0, "xi": 0.0, "growth": 0.0, "marked": 0})
    w["cases"] += 1
    need(sm["verdict"] == tr["expected_verdict"],
         "verdict %s, expected %s (%s)" % (sm["verdict"], tr["expected_verdict"],
                                           "; ".join(sm.get("reasons", []))))
    ev = tr["event"]
    settings = sm["settings"]["characteristics"]
    amp_min = math.radians(settings["min_amp_psi_deg"])
    usable = ch["usable"].to_numpy(int)
    present = ch["present"].to_numpy(int)
    evcol = ch["event"].to_numpy(float)  # empty = not in an event
    reason = ch["reason"].astype(str).to_numpy()
    t0, t1, tm = (ch[c].to_numpy(float) for c in ("t_start_s", "t_end_s", "t_mid_s"))

    clip = tr["faults"]["clip"]
    if clip is not None:
        need(recording is not None, "a clipped channel: the recording is needed")
        tc = clipped_times(recording, clip)
        need(len(tc) > 0 and tc.min() >= clip["t_s"],
             "clipped samples of %s not after %.2f s" % (recording, clip["t_s"]))
        hit = np.array([np.any((tc >= a) & (tc <= b)) for a, b in zip(t0, t1)])
        need(hit.sum() > 0, "no window overlaps the clip")
        marked = np.array(["lateral_invalid" in r for r in reason])
        eta_col = ch["eta_m"].to_numpy(float)
        bad = hit & ((usable != 0) | ~marked | np.isfinite(eta_col))
        need(not bad.any(), "%d of %d windows over clipped samples are not marked "
             "lateral_invalid or give an eta (first at %.3f s)"
             % (bad.sum(), hit.sum(), tm[bad][0] if bad.any() else 0))
        w["marked"] = max(w["marked"], int(hit.sum()))

    if not ev["present"]:
        need(len(sm["events"]) == 0, "%d events in a recording without one" % len(sm["events"]))
        need(len(sm.get("reasons", [])) > 0, "verdict none without reasons")
        return "verdict none, no event"

    tab = ev["table"]
    tt = np.array([r["t_s"] for r in tab])
    ft = np.array([r["f_hz"] for r in tab])
    lt = np.array([r["lambda_m"] for r in tab])
    at = np.array([r["amp_psi_rad"] for r in tab])
    i0, i1 = ev["interior_start_s"], ev["interior_end_s"]
    if clip is not None:
        i1 = min(i1, clip["t_s"])
    inter = ((t0 >= i0) & (t1 <= i1) & (np.interp(t0, tt, at) >= 2 * amp_min)
             & (np.interp(t1, tt, at) >= 2 * amp_min))
    n = int(inter.sum())
    need(n >= 3, "only %d windows in the interior %.2f-%.2f s" % (n, i0, i1))
    need(np.all((usable[inter] == 1) & (present[inter] == 1) & np.isfinite(evcol[inter])),
         "interior windows not usable/present/in an event at %s s"
         % np.round(tm[inter & ~((usable == 1) & (present == 1) & np.isfinite(evcol))], 3))
    events = sorted(set(evcol[inter].astype(int)), key=lambda k: -np.sum(evcol[inter] == k))
    main = events[0]
    ef = np.abs(ch["f_hz"].to_numpy(float)[inter] / np.interp(tm[inter], tt, ft) - 1)
    el = np.abs(ch["lambda_m"].to_numpy(float)[inter] / np.interp(tm[inter], tt, lt) - 1)
    ee = np.abs(ch["eta_m"].to_numpy(float)[inter] / ev["eta_m"] - 1)
    ex = np.abs(wrap180(ch["xi_deg"].to_numpy(float)[inter] - ev["xi_deg"]))
    w["windows"] += n
    for k, v in (("f", ef), ("lambda", el), ("eta", ee), ("xi", ex)):
        w[k] = max(w[k], float(np.max(v)))
    for name, v, tol, unit in (("f", ef, F_TOL, "%"), ("lambda", el, LAMBDA_TOL, "%"),
                               ("eta", ee, ETA_TOL, "%"), ("xi", ex, XI_TOL, "deg")):
        j = int(np.argmax(v))
        need(v[j] < tol, "%s error %.3g%s at t = %.3f s (target < %g%s)"
             % (name, v[j] * (100 if unit == "%" else 1), unit, tm[inter][j],
                tol * (100 if unit == "%" else 1), unit))
    e = [x for x in sm["events"] if x["index"] == main]
    need(len(e) == 1, "main event %d not in the summary" % main)
    e = e[0]
    g, gm = ev["growth_per_s"], e["growth_per_s"]
    need(gm is not None, "main event without a growth rate")
    if g != 0:
        rel = abs(gm / g - 1)
        w["growth"] = max(w["growth"], rel)
        need(rel < GROWTH_TOL and gm * g > 0,
             "growth %.4g 1/s, true %.4g (error %.1f %%, target < 25 %% and same sign)"
             % (gm, g, 100 * rel))
    else:
        w["growth"] = max(w["growth"], abs(gm))
        need(abs(gm) < GROWTH_ABS, "growth %.4g 1/s, true 0 (target |g| < 0.1)" % gm)
    msg = ("%d interior windows, worst f %.3f %%, lambda %.3f %%, eta %.3f %%, xi %.2f deg, "
           "growth %.4g (true %.4g)" % (n, 100 * ef.max(), 100 * el.max(), 100 * ee.max(),
                                        ex.max(), gm, g))
    if fig611:
        msg += "; " + check_fig611(sm, ch, tr)
    return msg


def check_fig611(sm, ch, tr):
    """Thesis section 6.1, figure 6.11, on the nominal flight228."""
    need(sm["verdict"] == "shimmy", "verdict %s" % sm["verdict"])
    e = sm["events"][0]
    need(15.3 < e["t_start_s"] < 16.2, "event starts at %.2f s, not near 16 s" % e["t_start_s"])
    # issue 13: one event over the clipped lateral stretch (the yaw stays valid
    # there), with the motion's peak yaw, 13.4-13.5 deg near 18.5 s
    need(len(sm["events"]) == 1, "%d events, expected one over the clipped stretch"
         % len(sm["events"]))
    need(e["t_end_s"] > tr["faults"]["clip"]["t_s"] + 1.0, "the event ends at %.2f s, before "
         "the clipped stretch ends" % e["t_end_s"])
    need(13.4 <= e["peak_psi_deg"] <= 13.5 and 18.3 < e["t_peak_psi_s"] < 18.8,
         "peak yaw %.3f deg at %.2f s (expected 13.4-13.5 deg near 18.5 s)"
         % (e["peak_psi_deg"], e["t_peak_psi_s"]))
    need(e["yaw_only_windows"] > 0, "no yaw-only window in the event")
    rng = (("f_hz", 12.2, 13.5), ("lambda_m", 4.2, 4.7), ("lambda_over_a", 50, 60),
           ("eta_over_a", 5, 6), ("xi_deg", 215, 235))
    for k, lo, hi in rng:
        need(lo < e[k] < hi, "event median %s = %.4g outside %g-%g" % (k, e[k], lo, hi))
        # every window of the event: within the range, widened by the accuracy
        # target where the truth itself touches the range's ends (f 13.49 Hz at 15.4 s)
        tol = {"f_hz": 0.01, "lambda_m": 0.02, "lambda_over_a": 0.02}.get(k, 0.0)
        need(lo * (1 - tol) < e[k + "_min"] and e[k + "_max"] < hi * (1 + tol),
             "event %s range %.4g-%.4g outside %g-%g (+-%g %%)"
             % (k, e[k + "_min"], e[k + "_max"], lo, hi, 100 * tol))
        sel = (ch["event"].to_numpy(float) == e["index"]) & \
              (ch["t_mid_s"].to_numpy(float) >= tr["event"]["interior_start_s"]) & \
              (ch["usable"].to_numpy(int) == 1)  # section 6.1 measured both motions
        v = ch[k].to_numpy(float)[sel]
        v = v[np.isfinite(v)]  # yaw-only windows have no eta, xi
        need(np.all((v > lo) & (v < hi)), "%s of interior event windows %.4g-%.4g outside "
             "%g-%g" % (k, v.min(), v.max(), lo, hi))
    out = [m for m, inside in e["inside"].items() if not inside]
    need(len(e["inside"]) == 10 and not out, "outside the circle of %s" % out)
    return ("figure 6.11: event %.2f-%.2f s, f %.2f-%.2f Hz, lambda %.2f-%.2f m, "
            "lambda/a %.1f, eta/a %.2f, xi %.1f deg, inside all 10 circles"
            % (e["t_start_s"], e["t_end_s"], e["f_hz_min"], e["f_hz_max"], e["lambda_m_min"],
               e["lambda_m_max"], e["lambda_over_a"], e["eta_over_a"], e["xi_deg"]))


def main(argv):
    with open(argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    validator = jsonschema.Draft202012Validator(schema)
    worst, failed = {}, 0
    with open(argv[2], encoding="utf-8") as f:
        cases = [line.split() for line in f if line.strip()]
    for c in cases:
        label, char_path, summary_path, truth_path = c[:4]
        extra = c[4:]
        fig611 = "fig611" in extra
        rec = [x for x in extra if x != "fig611"]
        try:
            msg = check_case(validator, label, char_path, summary_path, truth_path,
                             rec[0] if rec else None, fig611, worst)
            print("[       OK ] identify %s: %s" % (label, msg))
        except (Failure, OSError, KeyError, ValueError, IndexError) as ex:
            print("[  FAILED  ] identify %s: %s" % (label, ex))
            failed += 1
    with open(argv[3], "w", encoding="utf-8") as f:
        for s, w in worst.items():
            if w["windows"] == 0:
                f.write("  %-10s %2d cases: verdict none every time\n" % (s, w["cases"]))
                continue
            f.write("  %-10s %2d cases, %4d interior windows: worst f %.3f %%, lambda %.3f %%, "
                    "eta %.3f %%, xi %.2f deg, growth %s%s\n"
                    % (s, w["cases"], w["windows"], 100 * w["f"], 100 * w["lambda"],
                       100 * w["eta"], w["xi"],
                       ("%.4f 1/s (abs)" % w["growth"]) if s == "forced"
                       else ("%.1f %%" % (100 * w["growth"])),
                       (", %d windows over clipped samples marked" % w["marked"])
                       if w["marked"] else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

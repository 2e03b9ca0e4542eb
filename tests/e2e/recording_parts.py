"""recording_parts.py - the bundled recording written as several files, as
acquisition systems split recordings, each read through the gear file's
`[recording] files = ...` or a channel's `file = ...` by `shimmy identify`
and compared with the same recording as one exact MAT v5 file
(tests/e2e/test_recording_parts.sh runs it).

    recording_parts.py SHIMMY WORKDIR [RATE ...]

The recording at each rate and the reference come from recording_forms.py
(flight228 resampled with scipy.signal.resample_poly, written by
scipy.io.savemat). The shapes:
  - two CSV parts (split inside the event, times %.9g);
  - a CSV part and a MAT v5 part (scipy.io.savemat);
  - two CSV parts with 0.29 s missing between them (outside the event);
  - Unix-time parts (times %.6f since the epoch);
  - the slow channels (GS, STRUT_DEFL, STRUT_P) in a second file at 1/16 of
    the rate (decimated by resample_poly, anti-aliased), starting 1 s before
    the main file and ending 1 s after it, relative times; and with ISO-8601
    times against a main file in Unix seconds.
Each must give the reference's verdict and, per event, f within 0.05 %, eta
within 0.5 % and xi within 0.3 deg (with the slow channels in another file
also the event speed V within 0.1 %). At the first rate the refusals are
checked by their messages: parts at different rates, overlapping parts,
parts out of order, a part without a channel, a channel's file whose times
do not overlap the recording's, a channel's file faster than the recording,
a recording argument that is not one of the parts (a usage error naming
both). Also at the first rate:
a marker column (0, TD, GEAR_UP) across Unix-time parts: the labels are
events of the recording with their times and wall clock (summary
recording_events, info --json events), and analyse's event line and the
report's event table give the wall-clock start. Units from the metadata
block above the header (a "Units:" list, "Channel N unit:" lines) when the
columns and the gear file give none.

Prints one line per check in the format of tests/e2e/lib.sh. Exit status 0
when every check passed.
"""
import os
import re
import sys

import numpy as np
import scipy.io
import scipy.signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import recording_forms as rf  # noqa: E402  (reads SHIMMY WORKDIR [RATE ...] too)

SLOW = ["GS", "STRUT_DEFL", "STRUT_P"]
DECIM = 16


def csv_part(path, t, cols, mask, tfmt="%.9g", offset=0.0, header0="time [s]"):
    heads = list(cols.keys())
    rf.write_text(path, ",".join([header0] + heads),
                  rf.fmt_rows([tfmt % x for x in t[mask] + offset],
                              {k: c[mask] for k, c in cols.items()}))


def mat_part(path, t, cols, mask):
    scipy.io.savemat(path, {"time": t[mask].reshape(-1, 1),
                            **{rf.plain(h): c[mask].reshape(-1, 1) for h, c in cols.items()}})


def files_gear(names, extra=""):
    g = rf.gear_text()
    return g.replace("time = time", "time = time\nfiles = %s%s" % (" ".join(names), extra))


def side_gear(side, time_line="time = time"):
    g = rf.gear_text(time_line)
    for ch in SLOW:
        g = g.replace("[channel %s]\n" % ch, "[channel %s]\nfile = %s\n" % (ch, side))
    return g


def slow_file(path, t, cols, rate, pad_s=1.0, shift_s=0.0, header0="time [s]",
              times=None, decim=DECIM):
    """The slow channels, anti-aliased and decimated by `decim`, on a grid
    that starts pad_s before the recording (+ shift_s)."""
    heads = [h for h in cols if rf.plain(h) in SLOW]
    npad = int(round(pad_s * rate))
    ys = {}
    for h in heads:
        x = cols[h]
        xp = np.concatenate([np.full(npad, x[0]), x, np.full(npad, x[-1])])
        ys[h] = scipy.signal.resample_poly(xp, 1, decim) if decim > 1 else xp
    n = len(next(iter(ys.values())))
    ts = t[0] - npad / rate + shift_s + np.arange(n) * decim / rate
    text = times(ts) if times is not None else ["%.9g" % x for x in ts]
    rf.write_text(path, ",".join([header0] + heads), rf.fmt_rows(text, ys))


V_TOL = 1e-3


def check_same(ref, rec, gear, name, tag, speed=False):
    """The same verdict, f, eta, xi; with speed also the event speed V
    (from the ground-speed channel) within 0.1 %."""
    got, msg = rf.run_identify(rec, gear, tag)
    if got is None:
        rf.report(False, name, msg)
        return None
    d = rf.compare(ref, got)
    if d == "" and speed:
        for a, b in zip(ref["events"], got["events"]):
            if abs(b["v_mps"] / a["v_mps"] - 1) > V_TOL:
                d = "event at %.2f s: V %.6g m/s (ref %.6g)" % (a["t_start_s"], b["v_mps"],
                                                               a["v_mps"])
    rf.report(d == "", name + " gives the same verdict, f, eta, xi" + (", V" if speed else ""),
              d)
    return got


def check_refused(rec, gear, name, tag, expect):
    got, msg = rf.run_identify(rec, gear, tag)
    ok = got is None and re.search(expect, msg) is not None
    rf.report(ok, name + " is refused with a clear message",
              "got: %s" % (msg if got is None else "exit 0"))


def clock_ms(t):
    """The wall-clock text shimmy prints for time t (s) of the recording."""
    a = rf.START + rf.dt.timedelta(seconds=float(t))
    a = a.replace(microsecond=0) + rf.dt.timedelta(milliseconds=round(a.microsecond / 1000.0))
    return a.strftime("%Y-%m-%dT%H:%M:%S.") + "%03dZ" % (a.microsecond // 1000)


def markers(t, cols, rate, ref):
    """A marker column (0, TD at 12.6 s, GEAR_UP at 19.0 s) in Unix-time
    parts: the labels are events of the recording with their times and wall
    clock in `info --json`, in the summary (recording_events), and the
    analysis' printed event lines and the report's event table give the
    wall-clock start."""
    import json
    import subprocess
    heads = list(cols.keys())
    n = len(t)
    i_td, i_up = int(round(2.6 * rate)), int(round(9.0 * rate))
    mk = np.full(n, "0", dtype=object)
    mk[i_td], mk[i_up] = "TD", "GEAR_UP"
    half = np.arange(n) < n // 2
    names = []
    for k, part in enumerate([half, ~half]):
        nm = "mk%d_%d.csv" % (k + 1, rate)
        lines = rf.fmt_rows(["%.6f" % x for x in t[part] + rf.EPOCH],
                            {h: c[part] for h, c in cols.items()})
        lines = [a + "," + m for a, m in zip(lines, mk[part])]
        rf.write_text(os.path.join(rf.WORK, nm), ",".join(["time"] + heads + ["Marker"]), lines)
        names.append(nm)
    rec = os.path.join(rf.WORK, names[0])
    gear = files_gear(names)
    got = check_same(ref, rec, gear, "%g Hz: Unix-time parts with a marker column" % rate,
                     "markers_%d" % rate)
    if got is None:
        return
    origin = np.floor(rf.EPOCH + t[0])
    want = [("TD", t[i_td]), ("GEAR_UP", t[i_up])]
    ev = got.get("recording_events", [])
    ok = len(ev) == 2 and all(
        e["label"] == w[0] and e["source"] == "Marker" and
        abs(e["t_s"] - (rf.EPOCH + w[1] - origin)) < 2e-6 and e["t_clock"] == clock_ms(w[1])
        for e, w in zip(ev, want))
    rf.report(ok, "%g Hz: the marker labels are events of the recording in the summary, with "
              "times and wall clock (TD in the first part, GEAR_UP in the second)" % rate,
              "got %s, want %s" % (ev, [(w[0], rf.EPOCH + w[1] - origin, clock_ms(w[1]))
                                        for w in want]))
    ts = got["events"][0]["t_start_s"] if got["events"] else float("nan")
    rf.report(got["events"] and got["events"][0].get("t_start_clock") ==
              clock_ms(ts + origin - rf.EPOCH),
              "%g Hz: the summary's event has its wall-clock start" % rate,
              str(got["events"][0] if got["events"] else None))
    gp = os.path.join(rf.WORK, "markers_%d.gear" % rate)
    p = subprocess.run([rf.SHIMMY, "info", rec, "--gear", gp, "--json"], capture_output=True,
                       text=True)
    ij = json.loads(p.stdout) if p.returncode == 0 else {}
    ie = ij.get("events", [])
    rf.report([e["label"] for e in ie] == ["TD", "GEAR_UP"] and
              ie[1]["t_clock"] == clock_ms(want[1][1]),
              "%g Hz: info --json lists the recording's events" % rate, p.stderr + str(ie))
    out = os.path.join(rf.WORK, "markers_out_%d" % rate)
    p = subprocess.run([rf.SHIMMY, "analyse", rec, "--gear", gp, "-o", out, "--force"],
                       capture_output=True, text=True)
    line = re.search(r"^event 1: [0-9.]+-[0-9.]+ s \(from ([0-9T:.Z-]+)\): shimmy", p.stdout,
                     re.M)
    rf.report(line is not None and line.group(1) == clock_ms(ts + origin - rf.EPOCH),
              "%g Hz: analyse prints the event's wall-clock start" % rate,
              p.stdout[:300] + p.stderr[-300:])
    html = open(os.path.join(out, "report.html"), encoding="utf-8").read() \
        if p.returncode == 0 else ""
    ok = all(s in html for s in ["Events in time order", clock_ms(want[0][1]),
                                 clock_ms(want[1][1]), "GEAR_UP",
                                 clock_ms(ts + origin - rf.EPOCH)])
    rf.report(ok, "%g Hz: the report's event table lists the marker events and the event, "
              "with wall-clock times" % rate)


def metadata_units(t, cols, rate, ref):
    """Units from the metadata block above the header when the columns have
    none (and the gear file gives none): a "Units:" list (comma file, one per
    column) and "Channel N unit:" lines (tab file)."""
    heads = [rf.plain(h) for h in cols]
    units = [h.split(" [")[1].rstrip("]") for h in cols]
    gear = re.sub(r"(?m)^unit = .*\n", "", rf.gear_text())
    p = os.path.join(rf.WORK, "meta_units_%d.csv" % rate)
    pre = "Test: FT-228\nUnits: %s\nSample rate: %g Hz\n\n" % (", ".join(["s"] + units), rate)
    rf.write_text(p, ",".join(["time"] + heads), rf.fmt_rows(["%.6f" % x for x in t], cols),
                  pre=pre)
    check_same(ref, p, gear, "%g Hz: units from a 'Units:' line above the header" % rate,
               "meta_list_%d" % rate)
    p = os.path.join(rf.WORK, "meta_chan_%d.txt" % rate)
    pre = "Test: FT-228\n" + "".join("Channel %d unit: %s\n" % (k + 2, u)
                                    for k, u in enumerate(units)) + "\n"
    rf.write_text(p, "\t".join(["time [s]"] + heads),
                  rf.fmt_rows(["%.6f" % x for x in t], cols, "%.9g", "\t"), pre=pre)
    check_same(ref, p, gear, "%g Hz: units from 'Channel N unit:' lines above the header" % rate,
               "meta_chan_%d" % rate)
    # without them the gear file has no unit for the channels: refused
    p = os.path.join(rf.WORK, "meta_none_%d.csv" % rate)
    rf.write_text(p, ",".join(["time"] + heads), rf.fmt_rows(["%.6f" % x for x in t], cols),
                  pre="Test: FT-228\nSample rate: %g Hz\n\n" % rate)
    check_refused(p, gear, "%g Hz: no units anywhere" % rate, "meta_none_%d" % rate,
                  r"ACC_JD_X.*unit")


def main():
    os.makedirs(rf.WORK, exist_ok=True)
    W = rf.WORK
    for k, rate in enumerate(rf.RATES):
        t, cols = rf.base(rate)
        n = len(t)
        mat = os.path.join(W, "exact_%d.mat" % rate)
        scipy.io.savemat(mat, {"time": t.reshape(-1, 1),
                               **{rf.plain(h): c.reshape(-1, 1) for h, c in cols.items()}})
        ref, msg = rf.run_identify(mat, rf.gear_text(), "pexact_%d" % rate)
        if ref is None:
            rf.report(False, "%g Hz: the exact MAT file is analysed" % rate, msg)
            continue
        L = "%g Hz: " % rate
        half = np.arange(n) < n // 2
        # two CSV parts
        a, b = "p1_%d.csv" % rate, "p2_%d.csv" % rate
        csv_part(os.path.join(W, a), t, cols, half)
        csv_part(os.path.join(W, b), t, cols, ~half)
        check_same(ref, os.path.join(W, a), files_gear([a, b]), L + "two CSV parts",
                   "parts_csv_%d" % rate)
        # the second part given on the command line reads the same
        check_same(ref, os.path.join(W, b), files_gear([a, b]),
                   L + "two CSV parts (the second named)", "parts_csv2_%d" % rate)
        # CSV + MAT
        m = "p2_%d.mat" % rate
        mat_part(os.path.join(W, m), t, cols, ~half)
        check_same(ref, os.path.join(W, a), files_gear([a, m]), L + "a CSV part and a MAT part",
                   "parts_mat_%d" % rate)
        # a gap between the parts (outside the event)
        g1 = (t < 11.0)
        g2 = (t >= 11.29)
        ga, gb = "g1_%d.csv" % rate, "g2_%d.csv" % rate
        csv_part(os.path.join(W, ga), t, cols, g1, "%.6f")
        csv_part(os.path.join(W, gb), t, cols, g2, "%.6f")
        got = check_same(ref, os.path.join(W, ga), files_gear([ga, gb]),
                         L + "two CSV parts with 0.29 s missing between them",
                         "parts_gap_%d" % rate)
        if got is not None:
            tb = got["settings"]["motion"].get("time_base", "")
            rf.report("1 gap" in tb, L + "the gap between the parts is a gap of the time base",
                      tb)
        # Unix-time parts
        ua, ub = "u1_%d.csv" % rate, "u2_%d.csv" % rate
        csv_part(os.path.join(W, ua), t, cols, half, "%.6f", rf.EPOCH, "time")
        csv_part(os.path.join(W, ub), t, cols, ~half, "%.6f", rf.EPOCH, "time")
        check_same(ref, os.path.join(W, ua), files_gear([ua, ub]),
                   L + "two parts with Unix times", "parts_unix_%d" % rate)
        # slow channels in a second file
        main_cols = {h: c for h, c in cols.items() if rf.plain(h) not in SLOW}
        mp, sp = "main_%d.csv" % rate, "slow_%d.csv" % rate
        csv_part(os.path.join(W, mp), t, main_cols, np.ones(n, bool))
        slow_file(os.path.join(W, sp), t, cols, rate)
        check_same(ref, os.path.join(W, mp), side_gear(sp),
                   L + "slow channels in a second file at 1/%d of the rate" % DECIM,
                   "side_%d" % rate, speed=True)
        # absolute times: main in Unix seconds, the slow file in ISO 8601
        mu, si = "main_unix_%d.csv" % rate, "slow_iso_%d.csv" % rate
        csv_part(os.path.join(W, mu), t, main_cols, np.ones(n, bool), "%.6f", rf.EPOCH, "time")
        slow_file(os.path.join(W, si), t, cols, rate, header0="Time", times=rf.clock_text("iso"))
        check_same(ref, os.path.join(W, mu), side_gear(si),
                   L + "slow channels in an ISO-8601 file beside a Unix-time file",
                   "side_iso_%d" % rate, speed=True)
        if k != 0:
            continue
        markers(t, cols, rate, ref)
        metadata_units(t, cols, rate, ref)
        # ------------------------------------------------------ refusals --
        other = 1000.0 if rate != 1000.0 else 1024.0
        t2, cols2 = rf.base(other)
        half2 = np.arange(len(t2)) >= len(t2) // 2
        r2 = "r2_%d.csv" % rate
        csv_part(os.path.join(W, r2), t2, cols2, half2)
        check_refused(os.path.join(W, a), files_gear([a, r2]), L + "parts at different rates",
                      "parts_rate_%d" % rate,
                      r"r2_%d\.csv: sample rate %g Hz differs from .*p1_%d\.csv's %g Hz" % (
                          rate, other, rate, rate))
        ov = "ov_%d.csv" % rate
        csv_part(os.path.join(W, ov), t, cols, np.arange(n) >= n // 2 - int(0.1 * rate))
        check_refused(os.path.join(W, a), files_gear([a, ov]), L + "overlapping parts",
                      "parts_overlap_%d" % rate,
                      r"ov_%d\.csv starts at [0-9.]+ s, before .*p1_%d\.csv ends .*the parts "
                      r"overlap by %d samples" % (rate, rate, int(0.1 * rate)))
        check_refused(os.path.join(W, a), files_gear([b, a]), L + "parts out of order",
                      "parts_order_%d" % rate, r"list the parts in time order")
        mc = "mc_%d.csv" % rate
        csv_part(os.path.join(W, mc), t, {h: c for h, c in cols.items() if rf.plain(h) != "ACC_WO_X"},
                 ~half)
        check_refused(os.path.join(W, a), files_gear([a, mc]), L + "a part without a channel",
                      "parts_missing_%d" % rate,
                      r"mc_%d\.csv: no channel 'ACC_WO_X' \(.*p1_%d\.csv has it" % (rate, rate))
        check_refused(os.path.join(W, mp), files_gear([a, b]),
                      L + "a recording that is not one of the parts", "parts_notlisted_%d" % rate,
                      r"RECORDING or MOTION file '.*main_%d\.csv' is not one of the parts of "
                      r"the recording that .*parts_notlisted_%d\.gear:[0-9]+ lists "
                      r"\(\[recording\] files = p1_%d\.csv p2_%d\.csv\)" % (rate, rate, rate, rate))
        far = "far_%d.csv" % rate
        slow_file(os.path.join(W, far), t, cols, rate, shift_s=100.0)
        check_refused(os.path.join(W, mp), side_gear(far),
                      L + "a channel's file whose times do not overlap", "side_far_%d" % rate,
                      r"far_%d\.csv: channel 'GS' covers 1[0-9.]+ to 1[0-9.]+ s, the recording "
                      r"10 to [0-9.]+ s: the time ranges do not overlap" % rate)
        fast = "fast_%d.csv" % rate
        # twice the rate: the channels upsampled by 2
        heads = [h for h in cols if rf.plain(h) in SLOW]
        tf = t[0] + np.arange(2 * n - 1) / (2 * rate)
        ys = {h: np.interp(tf, t, cols[h]) for h in heads}
        rf.write_text(os.path.join(W, fast), ",".join(["time [s]"] + heads),
                      rf.fmt_rows(["%.9g" % x for x in tf], ys))
        check_refused(os.path.join(W, mp), side_gear(fast),
                      L + "a channel's file faster than the recording", "side_fast_%d" % rate,
                      r"fast_%d\.csv: channel 'GS' is sampled at %g Hz, faster than the "
                      r"recording's %g Hz: .*resample it" % (rate, 2 * rate, rate))
    return 1 if rf.FAILED else 0


if __name__ == "__main__":
    sys.exit(main())

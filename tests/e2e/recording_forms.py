"""recording_forms.py - the bundled recording re-exported the way
acquisition software, pandas, NumPy and Excel write files, each read by
`shimmy identify` and compared with the same recording as an exact MAT v5
file (tests/e2e/test_recording_forms.sh runs it).

    recording_forms.py SHIMMY WORKDIR [RATE ...]

For each rate (default 1000, 1024 and 2048 Hz) the flight228 recording
(testdata/flight228.csv, 1024 Hz) is resampled with scipy.signal.resample_poly
(1000 Hz: 125/128; 2048 Hz: 2/1; 1024 Hz: as it is), written as MAT v5 by
scipy.io.savemat (the reference: exact doubles, a `time` vector), and then
in each shape below. Each shape must give the reference's verdict and, for
every event, f within 0.05 %, eta within 0.5 % and xi within 0.3 deg; or,
where refusing is right, fail with the message checked here.

Prints one line per check in the format of tests/e2e/lib.sh. Exit status 0
when every check passed.
"""
import datetime as dt
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import scipy.io
import scipy.signal

F_TOL, ETA_TOL, XI_TOL = 5e-4, 5e-3, 0.3
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHIMMY, WORK = sys.argv[1], sys.argv[2]
RATES = [float(r) for r in sys.argv[3:]] or [1000.0, 1024.0, 2048.0]
FAILED = 0

# The recording's wall-clock start for the absolute time forms (UTC).
START = dt.datetime(2026, 3, 14, 10, 22, 21, 123456, tzinfo=dt.timezone.utc)
EPOCH = START.timestamp()  # 1773483741.123456 at t = 0 (the file starts at 10 s)


def report(ok, name, detail=""):
    global FAILED
    if ok:
        print("[       OK ] %s" % name)
    else:
        FAILED += 1
        print("[  FAILED  ] %s%s" % (name, (": " + detail) if detail else ""))


def base(rate):
    """Time (s) and channels {header: values} of flight228 at `rate`."""
    d = pd.read_csv(os.path.join(ROOT, "testdata", "flight228.csv"))
    t = d.iloc[:, 0].to_numpy()
    cols = {}
    if rate == 1024.0:
        for c in d.columns[1:]:
            cols[c] = d[c].to_numpy()
        return t, cols
    up, down = (125, 128) if rate == 1000.0 else (2, 1)
    n = int(math.floor((len(t) - 1) * up / down)) + 1
    tn = t[0] + np.arange(n) / rate
    for c in d.columns[1:]:
        x = d[c].to_numpy()
        bad = np.isnan(x)
        xf = x.copy()
        if bad.any():
            xf[bad] = np.interp(t[bad], t[~bad], x[~bad])
        y = scipy.signal.resample_poly(xf, up, down)[:n]
        if bad.any():  # the dropouts stay dropouts
            near = np.clip(np.round((tn - t[0]) * 1024.0).astype(int), 0, len(t) - 1)
            y[bad[near]] = np.nan
        cols[c] = y
    return tn, cols


def plain(h):
    """Channel name without its unit."""
    return h.split(" [")[0]


def gear_text(time_line="time = time"):
    g = open(os.path.join(ROOT, "testdata", "flight228.gear")).read()
    return g.replace("time = time", time_line)


def run_identify(rec, gear, tag):
    out = os.path.join(WORK, tag + ".char.csv")
    js = os.path.join(WORK, tag + ".json")
    gp = os.path.join(WORK, tag + ".gear")
    open(gp, "w").write(gear)
    p = subprocess.run([SHIMMY, "identify", rec, "--gear", gp, "-o", out, "--json", js],
                       capture_output=True, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip()
    return json.load(open(js)), p.stderr


def compare(ref, got):
    """'' when got matches ref (verdict, and f, eta, xi of each event)."""
    if got["verdict"] != ref["verdict"]:
        return "verdict %s, expected %s" % (got["verdict"], ref["verdict"])
    if len(got["events"]) != len(ref["events"]):
        return "%d events, expected %d" % (len(got["events"]), len(ref["events"]))
    worst = []
    for a, b in zip(ref["events"], got["events"]):
        df = abs(b["f_hz"] / a["f_hz"] - 1)
        de = abs(b["eta_m"] / a["eta_m"] - 1)
        dx = abs(b["xi_deg"] - a["xi_deg"])
        if df > F_TOL or de > ETA_TOL or dx > XI_TOL:
            return "event at %.2f s: f %.6g (ref %.6g), eta %.6g (ref %.6g), xi %.4g (ref %.4g)" % (
                a["t_start_s"], b["f_hz"], a["f_hz"], b["eta_m"], a["eta_m"], b["xi_deg"],
                a["xi_deg"])
        worst.append(max(df / F_TOL, de / ETA_TOL, dx / XI_TOL))
    return ""


# ------------------------------------------------------------ writers --

def fmt_rows(t_text, cols, fmt="%.9g", delim=",", decimal="."):
    """Lines of time text + channel values; NaN as empty cells."""
    vals = []
    for c in cols.values():
        s = np.char.mod(fmt, c).astype(object)
        s[np.isnan(c)] = ""
        if decimal != ".":
            s = np.array([v.replace(".", decimal) for v in s], dtype=object)
        vals.append(s)
    lines = []
    for i, tt in enumerate(t_text):
        lines.append(delim.join([tt] + [v[i] for v in vals]))
    return lines


def write_text(path, header, lines, newline="\n", encoding="utf-8", pre=""):
    with open(path, "w", encoding=encoding, newline="") as f:
        f.write(pre + header + newline + newline.join(lines) + newline)


def numeric_time(fmt, offset=0.0, scale=1.0):
    return lambda t: [fmt % v for v in (t + offset) * scale]


def clock_text(kind):
    def f(t):
        out = []
        for v in t:
            a = START + dt.timedelta(seconds=float(v))
            if kind == "iso":
                out.append(a.strftime("%Y-%m-%dT%H:%M:%S.%fZ"))
            elif kind == "date_tod":
                out.append(a.strftime("%Y-%m-%d,%H:%M:%S.%f"))
            else:  # IRIG day of year, ms
                ms = int(round(a.microsecond / 1000.0))
                b = a + dt.timedelta(milliseconds=ms - a.microsecond / 1000.0)
                out.append(b.strftime("%j:%H:%M:%S.") + "%03d" % (b.microsecond // 1000 % 1000))
        return out
    return f


def variants(t, cols, rate):
    """(name, file, gear, expect) with expect None (same results) or a regex
    the refusal must match."""
    heads = list(cols.keys())
    names = [plain(h) for h in heads]
    v = []

    def simple(name, header0, times, gear_time="time = time", ext="csv", fmt="%.9g", **kw):
        p = os.path.join(WORK, "%s_%d.%s" % (name, rate, ext))
        write_text(p, ",".join([header0] + heads), fmt_rows(times(t), cols, fmt), **kw)
        v.append((name, p, gear_text(gear_time), None))

    simple("time_f6", "time [s]", numeric_time("%.6f"))
    simple("time_f4", "time [s]", numeric_time("%.4f"))
    simple("time_g9", "time [s]", numeric_time("%.9g"))
    simple("time_of_day_f6", "time", numeric_time("%.6f", 37341.123456))
    simple("unix_s_f6", "time", numeric_time("%.6f", EPOCH))
    simple("time_ms", "time [ms]", numeric_time("%.3f", 0, 1e3))
    simple("time_int_ms", "time [ms]", numeric_time("%.0f", 0, 1e3))
    simple("t_us", "t_us", numeric_time("%.0f", 0, 1e6), "time = t_us")
    simple("unix_ms", "timestamp", numeric_time("%.0f", EPOCH, 1e3), "time = timestamp")
    simple("unix_us", "timestamp", numeric_time("%.0f", EPOCH, 1e6), "time = timestamp")
    simple("iso8601", "Time", clock_text("iso"), "time = Time")
    simple("date_time_of_day", "Date,Time", clock_text("date_tod"), "time = Time")
    simple("irig", "Time", clock_text("irig"), "time = Time")

    # pandas to_csv defaults: an unnamed index column, shortest round-trip floats
    df = pd.DataFrame({"time [s]": t, **cols})
    p = os.path.join(WORK, "pandas_%d.csv" % rate)
    df.to_csv(p)
    v.append(("pandas_to_csv", p, gear_text(), None))
    # NumPy savetxt: the header as a '# ' comment, %.18e
    arr = np.column_stack([t] + list(cols.values()))
    p = os.path.join(WORK, "savetxt_%d.csv" % rate)
    np.savetxt(p, arr, delimiter=",", header=",".join(["time [s]"] + heads))
    v.append(("numpy_savetxt", p, gear_text(), None))
    # Excel "CSV UTF-8": byte-order mark, CRLF, 15 significant digits
    p = os.path.join(WORK, "excel_utf8_%d.csv" % rate)
    write_text(p, ",".join(["time [s]"] + heads), fmt_rows([repr(x) for x in t], cols, "%.15g"),
               newline="\r\n", encoding="utf-8-sig")
    v.append(("excel_csv_utf8", p, gear_text(), None))
    # Excel "CSV" in a decimal-comma locale: ';', decimal comma, Windows-1252
    p = os.path.join(WORK, "excel_de_%d.csv" % rate)
    hd = ";".join(["Zeit [s]"] + heads + ["Temperatur [\u00b0C]"])
    lines = fmt_rows([("%.15g" % x).replace(".", ",") for x in t],
                     {**cols, "T": np.full(len(t), 21.5)}, "%.15g", ";", ",")
    write_text(p, hd, lines, newline="\r\n", encoding="cp1252")
    v.append(("excel_csv_cp1252_decimal_comma", p, gear_text("time = Zeit"), None))
    # Excel "Unicode text": UTF-16 LE with mark, tab-delimited
    p = os.path.join(WORK, "excel_unicode_%d.txt" % rate)
    write_text(p, "\t".join(["time [s]"] + heads), fmt_rows(["%.15g" % x for x in t], cols,
                                                            "%.15g", "\t"),
               newline="\r\n", encoding="utf-16")
    v.append(("excel_unicode_text", p, gear_text(), None))
    # tab with decimal comma
    p = os.path.join(WORK, "tab_comma_%d.txt" % rate)
    write_text(p, "\t".join(["time [s]"] + heads),
               fmt_rows([("%.6f" % x).replace(".", ",") for x in t], cols, "%.9g", "\t", ","))
    v.append(("tab_decimal_comma", p, gear_text(), None))
    # a metadata block above the header
    p = os.path.join(WORK, "metadata_%d.csv" % rate)
    pre = ("Test: FT-228\nDate: 2026-03-14\nOperator: J. Smith\nSample rate: %g Hz\n"
           "Channels: %d\n\n" % (rate, len(heads) + 1))
    write_text(p, ",".join(["time [s]"] + heads), fmt_rows(["%.6f" % x for x in t], cols),
               pre=pre)
    v.append(("metadata_block", p, gear_text(), None))
    # a marker column the gear file does not use: 0, later text
    p = os.path.join(WORK, "marker_%d.csv" % rate)
    mk = np.where(np.arange(len(t)) == int(2.6 * rate), "TD", "0").astype(object)
    lines = fmt_rows(["%.6f" % x for x in t], cols)
    lines = [a + "," + m for a, m in zip(lines, mk)]
    write_text(p, ",".join(["time [s]"] + heads + ["Marker"]), lines)
    v.append(("marker_column", p, gear_text(), None))
    # missing rows outside the event (0.29 s at 11.0 s)
    keep = ~((t >= 11.0) & (t < 11.29))
    p = os.path.join(WORK, "dropout_%d.csv" % rate)
    write_text(p, ",".join(["time [s]"] + heads),
               fmt_rows(["%.6f" % x for x in t[keep]], {k: c[keep] for k, c in cols.items()}))
    v.append(("rows_missing_outside_the_event", p, gear_text(), None))
    # a nominal rate that disagrees with the time column: refused naming both
    p = os.path.join(WORK, "time_f6_%d.csv" % rate)
    wrong = 1000.0 if rate != 1000.0 else 1024.0
    v.append(("gear_rate_disagrees", p, gear_text("rate = %g" % wrong),
              r"\[recording\] rate = %g Hz, but the time column 'time' gives %g Hz" % (
                  wrong, rate)))
    # unlabelled milliseconds: refused naming the likely unit
    p = os.path.join(WORK, "ms_nounit_%d.csv" % rate)
    write_text(p, ",".join(["Time"] + heads), fmt_rows(["%.3f" % x for x in t * 1e3], cols))
    v.append(("unlabelled_ms", p, gear_text("time = Time"),
              r"time column 'Time' has no unit, and as seconds its values imply [0-9.]+ Hz.*"
              r"probably in ms"))
    return v


def dropout_inside(t, cols, rate, ref):
    """0.29 s of rows missing inside the event: noted; no usable window spans
    the gap; the events before and after it are still found."""
    heads = list(cols.keys())
    g0, g1 = 16.5, 16.79
    keep = ~((t >= g0) & (t < g1))
    p = os.path.join(WORK, "dropout_in_%d.csv" % rate)
    write_text(p, ",".join(["time [s]"] + heads),
               fmt_rows(["%.6f" % x for x in t[keep]], {k: c[keep] for k, c in cols.items()}))
    got, msg = run_identify(p, gear_text(), "dropin_%d" % rate)
    name = "%g Hz: rows missing inside the event" % rate
    if got is None:
        report(False, name, msg)
        return
    tb = got["settings"]["motion"].get("time_base", "")
    w = pd.read_csv(os.path.join(WORK, "dropin_%d.char.csv" % rate))
    across = w[(w.t_start_s < g1) & (w.t_end_s > g0)]
    bad = across[(across.usable == 1) | across.event.notna()]
    split = [e for e in got["events"] if e["t_start_s"] < g1 and e["t_end_s"] > g0]
    noted = "1 gap" in tb
    ok = (noted and len(across) > 0 and len(bad) == 0 and not split and
          got["verdict"] == ref["verdict"] and len(got["events"]) >= 1)
    report(ok, name + " splits the event (nothing computed across the gap)",
           "time_base '%s', %d of %d windows across the gap usable or in an event, "
           "%d events across it, verdict %s" % (tb, len(bad), len(across), len(split),
                                                got["verdict"]))


def main():
    os.makedirs(WORK, exist_ok=True)
    for rate in RATES:
        t, cols = base(rate)
        mat = os.path.join(WORK, "exact_%d.mat" % rate)
        scipy.io.savemat(mat, {"time": t.reshape(-1, 1),
                               **{plain(h): c.reshape(-1, 1) for h, c in cols.items()}})
        ref, msg = run_identify(mat, gear_text(), "exact_%d" % rate)
        if ref is None:
            report(False, "%g Hz: the exact MAT file is analysed" % rate, msg)
            continue
        report(ref["verdict"] == "shimmy" and len(ref["events"]) >= 1,
               "%g Hz: the exact MAT file gives shimmy (%d events)" % (rate, len(ref["events"])))
        for name, path, gear, expect in variants(t, cols, rate):
            got, msg = run_identify(path, gear, "%s_%d" % (name, rate))
            label = "%g Hz: %s" % (rate, name)
            if expect is not None:
                ok = got is None and re.search(expect, msg) is not None
                report(ok, label + " is refused with a clear message",
                       "got: %s" % (msg if got is None else "exit 0"))
                continue
            if got is None:
                report(False, label, msg)
                continue
            d = compare(ref, got)
            report(d == "", label + " gives the same verdict, f, eta, xi", d)
        dropout_inside(t, cols, rate, ref)
    return 1 if FAILED else 0


if __name__ == "__main__":
    sys.exit(main())

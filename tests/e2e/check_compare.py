#!/usr/bin/python3
"""check_compare.py OUTDIR MODE [ARGS] - checks the output directory of
`shimmy compare` (tests/e2e/test_compare.sh).

Every mode:
  - the files exist: comparison.json, differences.csv, report.html,
    report.pdf, figures/NN_name.png and .svg in pairs numbered 01.. without
    gaps; every SVG parses, every PNG decodes and is not blank;
  - comparison.json validates against tests/schema/comparison.schema.json
    (the event fields from summary.schema.json) and has the fields of
    DESIGN.md section 12 (shift_s,
    pairs[] with measured, simulated, difference with f_pct, lambda_pct,
    eta_pct, xi_deg in (-180, 180], growth_per_s, damping_ratio, metrics y_c
    and psi with magnitude, phase, combined, correlation; summary);
  - differences.csv has one row per window pair of comparison.json, with its
    columns;
  - report.pdf: pdftotext finds the title block (both recordings and gear
    files) and the summary's numbers (shift, both frequencies, the
    percentages, the Sprague & Geers numbers); report.html is
    self-contained with one inline SVG per figure and the summary.
Modes:
  self [TOL]                           shift 0, every difference 0, S&G 0,
                                       correlation 1 (within TOL, default 0:
                                       exactly; a motion file round trip
                                       through degrees changes the last bits)
  imposed SHIFT F_PCT ETA_PCT XI_DEG   main pair within 0.03 s, 0.3 points,
                                       2 points, 1 deg
  truth TRUTH_M.json TRUTH_S.json      synthetic recordings (shimmy simulate):
                                       main pair's eta and xi differences
                                       within 2 points and 1 deg of the two
                                       truth files' difference
  close SHIFT F ETA XI SG              the same model simulated twice: the
                                       main pair's |shift|, |f_pct|, |eta_pct|,
                                       |xi_deg| and both S&G combined errors
                                       below the given bounds
  render                               the common checks only
Prints the problems on stderr; exit status 1 when any check fails.
"""
import csv
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "report"))
import check_outputs  # noqa: E402

DIFFS = ["f_hz", "f_pct", "lambda_pct", "eta_pct", "xi_deg", "growth_per_s", "damping_ratio"]


def fail(msg):
    check_outputs.fail(msg)


def png_size(path):
    import struct
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">II", head[16:24])


def check_files(out):
    for name in ("comparison.json", "differences.csv", "report.html", "report.pdf"):
        if not os.path.isfile(os.path.join(out, name)):
            fail("%s missing" % name)
    fdir = os.path.join(out, "figures")
    names = sorted(os.listdir(fdir)) if os.path.isdir(fdir) else []
    stems = sorted({os.path.splitext(n)[0] for n in names})
    if len(stems) < 4:
        fail("figures: %d, expected 4 (stability, axle motion, characteristics, "
             "differences)" % len(stems))
    for k, stem in enumerate(stems):
        if not re.match(r"^%02d_[a-z0-9_]+$" % (k + 1), stem):
            fail("figures: %s out of sequence" % stem)
        for ext in ("png", "svg"):
            if stem + "." + ext not in names:
                fail("figures: %s.%s missing" % (stem, ext))
        prefix = os.path.join(fdir, stem)
        check_outputs.check_svg(prefix + ".svg")
        w, h = png_size(prefix + ".png")
        check_outputs.check_png(prefix + ".png", w, h)
    return stems


def check_schema(c):
    """comparison.json against tests/schema/comparison.schema.json, with the
    $defs of summary.schema.json (the event fields) merged in."""
    import jsonschema
    sdir = os.path.join(HERE, "..", "schema")
    with open(os.path.join(sdir, "comparison.schema.json"), encoding="utf-8") as f:
        schema = json.load(f)
    with open(os.path.join(sdir, "summary.schema.json"), encoding="utf-8") as f:
        summary = json.load(f)
    for k, v in summary["$defs"].items():
        schema["$defs"].setdefault(k, v)
    jsonschema.Draft202012Validator.check_schema(schema)
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(c))
    for e in errors[:3]:
        fail("comparison.json: %s: %s" % ("/".join(str(p) for p in e.path) or "(top)",
                                          e.message))


def check_json(out):
    with open(os.path.join(out, "comparison.json"), encoding="utf-8") as f:
        c = json.load(f)
    check_schema(c)
    for k in ("shift_s", "pairs", "summary", "measured", "simulated", "alignment"):
        if k not in c:
            fail("comparison.json: no %s" % k)
    if not c.get("pairs"):
        fail("comparison.json: no pair")
    for i, p in enumerate(c.get("pairs", [])):
        for side in ("measured", "simulated"):
            ev = p.get(side, {})
            for k in ("t_start_s", "t_end_s", "f_hz", "lambda_m", "eta_m", "xi_deg",
                      "growth_per_s", "damping_ratio"):
                if k not in ev:
                    fail("pair %d: %s has no %s" % (i + 1, side, k))
        d = p.get("difference", {})
        for k in DIFFS:
            if k not in d or k + "_stderr" not in d:
                fail("pair %d: difference has no %s (or its _stderr)" % (i + 1, k))
        xi = d.get("xi_deg")
        if xi is not None and not (-180.0 < xi <= 180.0):
            fail("pair %d: xi_deg %r outside (-180, 180]" % (i + 1, xi))
        for sig in ("y_c", "psi"):
            m = p.get("metrics", {}).get(sig, {})
            for k in ("magnitude", "phase", "combined", "correlation"):
                if k not in m:
                    fail("pair %d: metrics.%s has no %s" % (i + 1, sig, k))
    return c


def check_csv(out, c):
    with open(os.path.join(out, "differences.csv"), newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        fail("differences.csv: empty")
        return
    head = rows[0]
    want = ["pair", "t_mid_s", "t_mid_sim_s", "meas_f_hz", "sim_f_hz"] + \
        ["d_" + k for k in DIFFS] + ["d_%s_stderr" % k for k in DIFFS]
    for w in want:
        if w not in head:
            fail("differences.csv: no column %s" % w)
    n = sum(len(p.get("windows", [])) for p in c.get("pairs", []))
    if len(rows) - 1 != n:
        fail("differences.csv: %d rows, comparison.json has %d window pairs" %
             (len(rows) - 1, n))
    for r in rows[1:]:
        if len(r) != len(head):
            fail("differences.csv: a row of %d cells, header %d" % (len(r), len(head)))
            break


def main_pair(c):
    main = c["alignment"]["main_measured_event"]
    for p in c["pairs"]:
        if p["measured_event"] == main:
            return p
    return c["pairs"][0]


def pct(v):
    return "%.1f %%" % abs(v)


def check_reports(out, c, nfig, args):
    path = os.path.join(out, "report.pdf")
    text = subprocess.run(["pdftotext", path, "-"], capture_output=True, text=True).stdout
    flat = " ".join(text.split())
    p = main_pair(c)
    m, s, d = p["measured"], p["simulated"], p["difference"]
    want = ["Measured against simulated", "Sprague & Geers",
            c["measured"]["recording"], c["measured"]["gear"],
            c["simulated"]["recording"], c["simulated"]["gear"],
            "shifted by %+.3f s" % c["shift_s"],
            "%.2f Hz against %.2f Hz" % (s["f_hz"], m["f_hz"]),
            "%.3f m against %.3f m" % (s["eta_m"], m["eta_m"]),
            "psi magnitude %+.3f, phase %.3f, combined %.3f" % (
                p["metrics"]["psi"]["magnitude"], p["metrics"]["psi"]["phase"],
                p["metrics"]["psi"]["combined"])]
    if abs(d["f_pct"]) >= 0.05:
        want.append("frequency is %s %s than the measured one" % (
            pct(d["f_pct"]), "higher" if d["f_pct"] > 0 else "lower"))
    if abs(d["eta_pct"]) >= 0.05:
        want.append("eta is %s %s than the measured" % (
            pct(d["eta_pct"]), "larger" if d["eta_pct"] > 0 else "smaller"))
    want.extend(args)
    for w in want:
        # pdftotext may hyphenate nothing but breaks paths at '/': compare
        # without blanks around slashes
        ww = " ".join(w.split())
        if ww not in flat and ww.replace("/", "/ ") not in flat and \
                ww.replace(" ", "") not in flat.replace(" ", ""):
            fail("report.pdf: text %r not found" % w)
    html_path = os.path.join(out, "report.html")
    check_outputs.check_html(html_path, nfig)
    html = open(html_path, encoding="utf-8").read()
    if ("%.2f Hz against %.2f Hz" % (s["f_hz"], m["f_hz"])) not in html:
        fail("report.html: the summary's frequencies not found")


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, mode = argv[1], argv[2]
    stems = check_files(out)
    c = check_json(out)
    check_csv(out, c)
    if c.get("pairs"):
        check_reports(out, c, len(stems), [])
    if mode == "self":
        tol = float(argv[3]) if len(argv) > 3 else 0.0
        if abs(c["shift_s"]) > tol:
            fail("self: shift %r, expected 0" % c["shift_s"])
        for i, p in enumerate(c["pairs"]):
            for k in DIFFS:
                if abs(p["difference"][k]) > tol:
                    fail("self: pair %d: %s = %r, expected 0" % (i + 1, k, p["difference"][k]))
            for sig in ("y_c", "psi"):
                mt = p["metrics"][sig]
                if abs(mt["magnitude"]) > 1e-9 + tol or abs(mt["phase"]) > 1e-6 + tol or \
                        abs(mt["combined"]) > 1e-6 + tol or abs(mt["correlation"] - 1) > 1e-9 + tol:
                    fail("self: pair %d: %s metrics %r, expected 0 (correlation 1)" %
                         (i + 1, sig, mt))
            for w in p["windows"]:
                for k in DIFFS:
                    if w["difference"][k] is not None and abs(w["difference"][k]) > tol:
                        fail("self: window difference %s = %r" % (k, w["difference"][k]))
                        break
    elif mode == "imposed":
        shift, f_pct, eta_pct, xi = (float(x) for x in argv[3:7])
        p = main_pair(c)
        d = p["difference"]
        got = (c["shift_s"], d["f_pct"], d["eta_pct"], d["xi_deg"])
        tol = (0.03, 0.3, 2.0, 1.0)
        names = ("shift_s", "f_pct", "eta_pct", "xi_deg")
        for g, w, t, n in zip(got, (shift, f_pct, eta_pct, xi), tol, names):
            if not abs(g - w) <= t:
                fail("imposed: %s = %.4f, expected %.4f +- %g" % (n, g, w, t))
        print("check_compare: imposed: shift %.4f s, f %+.3f %%, eta %+.3f %%, xi %+.3f deg" %
              got, file=sys.stderr)
    elif mode == "truth":
        tm, ts = (json.load(open(x, encoding="utf-8"))["event"] for x in argv[3:5])
        d = main_pair(c)["difference"]
        want_eta = 100.0 * (ts["eta_m"] - tm["eta_m"]) / tm["eta_m"]
        want_xi = (ts["xi_deg"] - tm["xi_deg"] + 180.0) % 360.0 - 180.0
        if not abs(d["eta_pct"] - want_eta) <= 2.0:
            fail("truth: eta_pct %.3f, truth %.3f +- 2" % (d["eta_pct"], want_eta))
        if not abs(d["xi_deg"] - want_xi) <= 1.0:
            fail("truth: xi_deg %.3f, truth %.3f +- 1" % (d["xi_deg"], want_xi))
        print("check_compare: truth: eta %+.3f %% (%+.3f), xi %+.3f deg (%+.3f), shift %+.4f s"
              % (d["eta_pct"], want_eta, d["xi_deg"], want_xi, c["shift_s"]), file=sys.stderr)
    elif mode == "close":
        bounds = [float(x) for x in argv[3:8]]
        p = main_pair(c)
        d = p["difference"]
        got = [abs(c["shift_s"]), abs(d["f_pct"]), abs(d["eta_pct"]), abs(d["xi_deg"]),
               max(p["metrics"]["y_c"]["combined"], p["metrics"]["psi"]["combined"])]
        for g, b, n in zip(got, bounds, ("shift_s", "f_pct", "eta_pct", "xi_deg", "S&G C")):
            if not g <= b:
                fail("close: |%s| = %.3g, expected <= %g" % (n, g, b))
        print("check_compare: close: |shift| %.3g s, |f| %.3g %%, |eta| %.3g %%, |xi| %.3g deg, "
              "S&G C %.3g" % tuple(got), file=sys.stderr)
    elif mode != "render":
        fail("unknown mode %s" % mode)
    return 1 if check_outputs.failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/python3
"""check_analyse.py OUTDIR VERDICT MIN_PAGES - checks the output directory of
`shimmy analyse` (tests/e2e/test_analyse.sh):

  - every file exists: report.html, report.pdf, characteristics.csv,
    motion.mat, summary.json, figures/NN_name.png and .svg in pairs,
    numbered 01.. without gaps, as listed in summary.json's "report";
  - every SVG parses as XML, every PNG decodes and is not blank
    (tests/report/check_outputs.py);
  - summary.json validates against tests/schema/summary.schema.json and has
    the expected verdict;
  - characteristics.csv reads back with the DESIGN.md section 7 columns
    first, one row per window of the summary, numbers where they should be;
  - motion.mat loads with scipy (time_s, y_c_m, psi_deg of one length);
  - report.pdf has at least MIN_PAGES pages, numbered in the footers, and
    pdftotext finds the verdict and, per event, the table's medians;
  - report.html is self-contained with one inline SVG per figure.
Prints the first problems on stderr; exit status 1 when any check fails.
"""
import csv
import json
import os
import re
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "report"))
import check_outputs  # noqa: E402

COLUMNS = ("t_start_s,t_end_s,t_mid_s,f_hz,v_mps,lambda_m,a_m,lambda_over_a,amp_y_m,"
           "amp_psi_deg,eta_m,eta_over_a,xi_deg,growth_per_s,damping_ratio").split(",")
MODELS = ["straight_tangent", "segel", "von_schlippe", "smiley", "parabolic", "kluiters",
          "rogers", "keldysh", "moreland", "modified_moreland"]


def fail(msg):
    check_outputs.fail(msg)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">II", head[16:24])


def check_summary(out, verdict):
    import jsonschema
    schema_path = os.path.join(HERE, "..", "schema", "summary.schema.json")
    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
        s = json.load(f)
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(s))
    for e in errors[:3]:
        fail("summary.json: %s: %s" % ("/".join(str(p) for p in e.path), e.message))
    if s.get("verdict") != verdict:
        fail("summary.json: verdict %r, expected %r" % (s.get("verdict"), verdict))
    return s


def check_csv(out, summary):
    with open(os.path.join(out, "characteristics.csv"), newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    if header[:len(COLUMNS)] != COLUMNS:
        fail("characteristics.csv: header starts %r" % header[:5])
    for m in MODELS:
        if "W_" + m not in header:
            fail("characteristics.csv: no column W_%s" % m)
    data = rows[1:]
    if len(data) != summary["windows"]["count"]:
        fail("characteristics.csv: %d rows, summary counts %d windows"
             % (len(data), summary["windows"]["count"]))
    for i, r in enumerate(data):
        if len(r) != len(header):
            fail("characteristics.csv: row %d has %d cells for %d columns" % (i + 2, len(r), len(header)))
            break
        for j in range(3):  # the times are always there
            float(r[j])
        for j, c in enumerate(r[:len(COLUMNS)]):
            if c != "":
                float(c)
    usable = sum(1 for r in data if r[header.index("usable")] == "1")
    if usable != summary["windows"]["usable"]:
        fail("characteristics.csv: %d usable rows, summary says %d" % (usable, summary["windows"]["usable"]))


def check_mat(out):
    import scipy.io
    m = scipy.io.loadmat(os.path.join(out, "motion.mat"))
    n = {k: m[k].size for k in ("time_s", "y_c_m", "psi_deg")}
    if len(set(n.values())) != 1 or n["time_s"] < 2:
        fail("motion.mat: lengths %r" % n)


def check_figures(out, summary):
    fdir = os.path.join(out, "figures")
    names = sorted(os.listdir(fdir))
    stems = sorted({os.path.splitext(n)[0] for n in names})
    for k, stem in enumerate(stems):
        if not re.match(r"^%02d_[a-z0-9_]+$" % (k + 1), stem):
            fail("figures: %s out of sequence (expected %02d_...)" % (stem, k + 1))
        for ext in ("png", "svg"):
            if stem + "." + ext not in names:
                fail("figures: %s.%s missing" % (stem, ext))
        prefix = os.path.join(fdir, stem)
        check_outputs.check_svg(prefix + ".svg")
        w, h = png_size(prefix + ".png")
        check_outputs.check_png(prefix + ".png", w, h)
    listed = summary.get("report", {}).get("figures", [])
    if sorted(listed) != sorted("figures/" + n for n in names):
        fail("summary.json: report.figures %r does not list figures/" % listed[:3])
    return stems


def check_pdf(out, summary, min_pages):
    path = os.path.join(out, "report.pdf")
    pages = check_outputs.pdf_pages(path)
    if pages < min_pages:
        fail("report.pdf: %d pages, expected at least %d" % (pages, min_pages))
    text = subprocess.run(["pdftotext", "-layout", path, "-"], capture_output=True,
                          text=True).stdout
    flat = " ".join(text.split())
    want = ["Verdict: %s" % summary["verdict"], "Settings and assumptions", "Channels",
            "page %d" % pages]
    for e in summary["events"]:
        want.append("%.2f" % e["f_hz"])
        want.append("%.3f" % e["lambda_m"])
        want.append("%.3f" % e["eta_m"])
        want.append("%.1f" % e["xi_deg"])
        want.append("Event %d: %.2f-%.2f s" % (e["index"], e["t_start_s"], e["t_end_s"]))
    if not summary["events"]:
        want.append("No event")
    for w in want:
        if w not in flat:
            fail("report.pdf: text %r not found" % w)


def main(argv):
    out, verdict, min_pages = argv[1], argv[2], int(argv[3])
    for f in ("report.html", "report.pdf", "characteristics.csv", "motion.mat",
              "summary.json", "figures"):
        if not os.path.exists(os.path.join(out, f)):
            fail("%s: missing" % f)
    if check_outputs.failures:
        return 1
    summary = check_summary(out, verdict)
    check_csv(out, summary)
    check_mat(out)
    stems = check_figures(out, summary)
    check_pdf(out, summary, min_pages)
    check_outputs.check_html(os.path.join(out, "report.html"), len(stems))
    return 1 if check_outputs.failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

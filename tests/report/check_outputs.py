#!/usr/bin/python3
"""check_outputs.py - validates figure and report files written by report/.

  check_outputs.py figure PREFIX WIDTH_PX HEIGHT_PX [TEXT...]
      PREFIX.svg parses as XML with an <svg> root; PREFIX.png is a PNG of
      WIDTH_PX x HEIGHT_PX (+-1) whose image data decompress to the right size
      and is not blank; PREFIX.pdf has 1 page and pdftotext finds every TEXT.
  check_outputs.py report PREFIX PAGES [TEXT...]
      PREFIX.pdf has PAGES pages and pdftotext finds every TEXT;
      PREFIX.html is self-contained (no external reference), its ids are
      unique, every local reference resolves, every inline SVG parses as XML.
  check_outputs.py html FILE NFIGURES
      the HTML checks alone, with NFIGURES inline SVGs.
Exit status 0 when every check passes; messages on stderr.
"""
import re
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

failures = []


def fail(msg):
    failures.append(msg)
    print("check_outputs: " + msg, file=sys.stderr)


def check_svg(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        fail("%s: not XML: %s" % (path, e))
        return
    if not root.tag.endswith("svg"):
        fail("%s: root element is %s" % (path, root.tag))


def check_png(path, w, h):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("%s: no PNG signature" % path)
        return
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if zlib.crc32(kind + body) & 0xFFFFFFFF != struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]:
            fail("%s: bad CRC in %s" % (path, kind))
            return
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    if ihdr is None:
        fail("%s: no IHDR" % path)
        return
    pw, ph, depth, ctype = ihdr[0], ihdr[1], ihdr[2], ihdr[3]
    if abs(pw - w) > 1 or abs(ph - h) > 1:
        fail("%s: %dx%d pixels, expected %dx%d" % (path, pw, ph, w, h))
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype, 1)
    raw = zlib.decompress(idat)
    if len(raw) != ph * (1 + pw * channels * depth // 8):
        fail("%s: image data %d bytes, expected %d" % (path, len(raw), ph * (1 + pw * channels * depth // 8)))
    if len(set(raw[1:: max(1, len(raw) // 5000)])) < 3:
        fail("%s: image looks blank" % path)


def pdf_pages(path):
    out = subprocess.run(["pdfinfo", path], capture_output=True, text=True)
    if out.returncode != 0:
        fail("%s: pdfinfo failed: %s" % (path, out.stderr.strip()))
        return -1
    m = re.search(r"^Pages:\s+(\d+)", out.stdout, re.M)
    return int(m.group(1)) if m else -1


def check_pdf(path, pages, texts):
    n = pdf_pages(path)
    if n != pages:
        fail("%s: %d pages, expected %d" % (path, n, pages))
    out = subprocess.run(["pdftotext", "-layout", path, "-"], capture_output=True, text=True)
    if out.returncode != 0:
        fail("%s: pdftotext failed" % path)
        return
    flat = " ".join(out.stdout.split())
    for t in texts:
        if " ".join(t.split()) not in flat:
            fail("%s: text %r not found" % (path, t))


def check_html(path, nfigures):
    html = open(path, encoding="utf-8").read()
    # external references of any kind (namespace names in xmlns are not loads)
    stripped = re.sub(r'\sxmlns(:\w+)?="[^"]*"', "", html)
    for pat in (r"https?:", r"\ssrc\s*=", r"<link\b", r"<script\b", r"<iframe\b",
                r"@import", r"file:"):
        if re.search(pat, stripped, re.I):
            fail("%s: external reference /%s/ found" % (path, pat))
    for m in re.finditer(r'href="([^"]*)"', stripped):
        # local fragments and inline data (cairo embeds raster images) only
        if not (m.group(1).startswith("#") or m.group(1).startswith("data:image/")):
            fail("%s: non-local href %r" % (path, m.group(1)))
    ids = re.findall(r'\sid="([^"]*)"', html)
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        fail("%s: %d duplicate ids, e.g. %s" % (path, len(dup), dup[:3]))
    idset = set(ids)
    for ref in re.findall(r'(?:href="#|url\(#)([^")]+)', html):
        if ref not in idset:
            fail("%s: reference to missing id %r" % (path, ref))
            break
    svgs = re.findall(r"<svg\b.*?</svg>", html, re.S)
    if len(svgs) != nfigures:
        fail("%s: %d inline SVGs, expected %d" % (path, len(svgs), nfigures))
    for k, s in enumerate(svgs):
        try:
            ET.fromstring(s)
        except ET.ParseError as e:
            fail("%s: inline SVG %d is not XML: %s" % (path, k + 1, e))
    if "<!DOCTYPE html>" not in html or "</html>" not in html:
        fail("%s: not a complete HTML document" % path)


def main(argv):
    if len(argv) >= 4 and argv[1] == "figure":
        prefix, w, h = argv[2], int(argv[3]), int(argv[4])
        check_svg(prefix + ".svg")
        check_png(prefix + ".png", w, h)
        check_pdf(prefix + ".pdf", 1, argv[5:])
    elif len(argv) >= 4 and argv[1] == "report":
        prefix, pages = argv[2], int(argv[3])
        check_pdf(prefix + ".pdf", pages, argv[4:])
        check_html(prefix + ".html", 4)
    elif len(argv) == 4 and argv[1] == "html":
        check_html(argv[2], int(argv[3]))
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

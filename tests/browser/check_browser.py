#!/usr/bin/python3
"""check_browser.py SHOT.png DOM.html NETLOG.json VERDICT|text:TEXT - checks what
headless Chromium made of report.html (tests/browser/run.sh):

  - the screenshot is a PNG that decodes and is not blank (at least 1 % of
    its filtered image bytes are neither 0 nor 255: a white page filters to
    0 and 255 only);
  - the rendered DOM holds the verdict box with "Verdict: VERDICT" (or, given
    text:TEXT, shows TEXT outside the figures: the comparison report) and
    references nothing external (no src/srcset, <link>, <script src>,
    <iframe>, <object>, <embed>, @import, url() or href other than a #fragment
    or inline data);
  - the network log (--log-net-log) shows no request made by the page (the
    page's requests carry the file:// network isolation key; Chromium's own
    background requests do not), so no resource load could fail.
Prints one line per check ("[       OK ] ..." / "[  FAILED  ] ...") and exits 1
when any fails.
"""
import html
import html.parser
import json
import re
import struct
import sys
import zlib

failed = 0


def result(ok, name, detail=""):
    global failed
    if ok:
        print("[       OK ] browser: " + name)
    else:
        failed += 1
        print("[  FAILED  ] browser: %s%s" % (name, (": " + detail) if detail else ""))


def png_ink(path):
    """(width, height, fraction of filtered bytes not 0/255), or raises."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("no PNG signature")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    if ihdr is None:
        raise ValueError("no IHDR")
    raw = zlib.decompress(idat)
    w, h, depth, ctype = ihdr[:4]
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype, 1)
    if len(raw) != h * (1 + w * channels * depth // 8):
        raise ValueError("image data of %d bytes for %dx%d" % (len(raw), w, h))
    ink = sum(1 for b in raw if b not in (0, 255))
    return w, h, ink / len(raw)


class Dom(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.external = []
        self.in_verdict = 0
        self.verdict_text = ""

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section" and "verdict" in (a.get("class") or ""):
            self.in_verdict = 1  # until its </section> (sections do not nest in it)
        for k in ("src", "srcset", "data", "poster", "background"):
            if k in a:
                self.external.append("%s %s=%r" % (tag, k, a[k]))
        if tag in ("link", "iframe", "object", "embed", "frame"):
            self.external.append("<%s>" % tag)
        for k in ("href", "xlink:href"):
            v = a.get(k)
            if v is not None and not (v.startswith("#") or v.startswith("data:")):
                self.external.append("%s %s=%r" % (tag, k, v))
        style = a.get("style") or ""
        for u in re.findall(r"url\(\s*['\"]?([^)'\"]*)", style):
            if not (u.startswith("#") or u.startswith("data:")):
                self.external.append("style url(%s)" % u)

    def handle_endtag(self, tag):
        if tag == "section":
            self.in_verdict = 0

    def handle_data(self, data):
        if self.in_verdict:
            self.verdict_text += data


def main(argv):
    shot, dom_path, netlog, verdict = argv[1:5]
    try:
        w, h, ink = png_ink(shot)
        result(ink >= 0.01, "screenshot %dx%d is not blank" % (w, h),
               "%.4f of the image bytes carry ink" % ink)
    except (OSError, ValueError, zlib.error) as e:
        result(False, "screenshot decodes", str(e))

    dom = open(dom_path, encoding="utf-8", errors="replace").read()
    p = Dom()
    p.feed(dom)
    if verdict.startswith("text:"):
        # a page without a verdict box (the comparison report): the text
        # must be in the rendered page
        want = " ".join(verdict[5:].split())
        body = re.sub(r"<style\b.*?</style>|<svg\b.*?</svg>", " ", dom, flags=re.S)
        body = " ".join(html.unescape(re.sub(r"<[^>]*>", " ", body)).split())
        result(want in body, "the DOM shows %r" % want[:80], "page text %r" % body[:120])
    else:
        text = " ".join(p.verdict_text.split())
        result(("Verdict: " + verdict) in text, "the DOM shows 'Verdict: %s'" % verdict,
               "verdict box text %r" % text[:120])
    styles = " ".join(re.findall(r"<style\b.*?</style>", dom, re.S))
    for u in re.findall(r"url\(\s*['\"]?([^)'\"]*)", styles):
        if not (u.startswith("#") or u.startswith("data:")):
            p.external.append("css url(%s)" % u)
    if re.search(r"@import", styles):
        p.external.append("css @import")
    result(not p.external, "the rendered DOM references nothing external",
           "; ".join(p.external[:5]))

    try:
        log = json.load(open(netlog, encoding="utf-8"))
        types = {v: k for k, v in log["constants"]["logEventTypes"].items()}
        page = []
        for e in log["events"]:
            q = e.get("params") or {}
            if types.get(e["type"]) == "URL_REQUEST_START_JOB" and "url" in q and \
                    "file://" in q.get("network_isolation_key", ""):
                page.append(q["url"])
        result(not page, "the page made no network request (no resource load to fail)",
               ", ".join(page[:5]))
    except (OSError, ValueError, KeyError) as e:
        result(False, "network log readable", str(e))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

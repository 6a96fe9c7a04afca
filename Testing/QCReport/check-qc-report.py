#!/usr/bin/env python3
"""Checks a `--qc-report` page the way a user's browser sees it, with code that shares nothing with the writer.

usage: check-qc-report.py CHROMIUM PAGE.html REPORT.json --expect good|bad [--screenshot OUT.png] [--min-images N]

- the page loads in headless Chromium with no network request made for it: Chromium's NetLog (--log-net-log) lists
  every URL request with the origin it was made for, and none may have been made for the page (the browser's own
  service requests, made for no origin, are not the page's); host names resolve to nothing, so no request leaves
  the machine whatever happens; and the page's source names no resource other than data: URIs (no <link>, no
  <script src>, no http(s) in an attribute other than an XML namespace), which covers local files too;
- every <img> decodes (a PNG decoder written here: chunk CRCs, inflate, the five row filters) to the size its
  width/height attributes give, and is not blank;
- the DOM Chromium built (--dump-dom) holds every summary row's value equal to the JSON report's field the row
  names (data-key is a JSON pointer), and the landmark table's residuals equal /constraints/residuals;
- the first line of the body is the verdict, and says what --expect says (a run that did not converge or that
  folds: "NOT CONVERGED" or "FOLDS");
- a 1280x1024 screenshot is not blank.
Prints one line per finding; exits 1 if there is one.
"""
import argparse
import base64
import html.parser
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile
import zlib

FAILURES = []


def fail(message):
    FAILURES.append(message)
    print("FAIL: " + message)


def decode_png(data):
    """Returns (width, height, channels, rows as bytes) of a PNG, or raises ValueError."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("no PNG signature")
    offset = 8
    idat = b""
    width = height = None
    channels = 0
    bit_depth = 8
    while offset < len(data):
        (length,) = struct.unpack(">I", data[offset:offset + 4])
        kind = data[offset + 4:offset + 8]
        body = data[offset + 8:offset + 8 + length]
        (crc,) = struct.unpack(">I", data[offset + 8 + length:offset + 12 + length])
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise ValueError("bad CRC in chunk " + kind.decode("latin-1"))
        if kind == b"IHDR":
            width, height, bit_depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour, 0)
            if bit_depth != 8 or channels == 0 or interlace != 0:
                raise ValueError("unsupported PNG form (depth %d, colour %d, interlace %d)" % (bit_depth, colour, interlace))
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        offset += 12 + length
    if width is None:
        raise ValueError("no IHDR")
    raw = zlib.decompress(idat)
    stride = width * channels
    if len(raw) != height * (stride + 1):
        raise ValueError("%d bytes of pixel data for %dx%d" % (len(raw), width, height))
    rows = []
    previous = bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
            elif kind != 0:
                raise ValueError("row filter %d" % kind)
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def blank(width, height, channels, rows):
    """True when one pixel value covers more than 99.5 % of the picture (a single colour, or nearly)."""
    counts = {}
    step = max(1, (width * height) // 40000)
    total = 0
    for y in range(0, height):
        row = rows[y]
        for x in range(0, width, step):
            pixel = row[x * channels:(x + 1) * channels]
            counts[pixel] = counts.get(pixel, 0) + 1
            total += 1
    return len(counts) < 2 or max(counts.values()) > 0.995 * total


class PageParser(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.images = []
        self.summary = []
        self.tables = {}
        self.texts = []
        self.verdict = None
        self.resources = []
        self._stack = []
        self._row = None
        self._cell = None
        self._table = None
        self._verdict = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self._stack.append(tag)
        for name, value in attrs:
            if value is None:
                continue
            if name in ("xmlns",) or name.startswith("xmlns:"):
                continue
            if re.match(r"\s*(https?|ftp|ws|wss)://", value, re.I) or (name in ("src", "href", "srcset", "poster",
                                                                                "data") and not value.startswith(
                                                                                    ("data:", "#"))):
                self.resources.append("<%s %s=%s>" % (tag, name, value[:80]))
            if name == "style" and re.search(r"url\(\s*['\"]?(?!data:|#)", value):
                self.resources.append("<%s style=%s>" % (tag, value[:80]))
        if tag == "link" or (tag == "script" and "src" in a) or tag in ("iframe", "object", "embed"):
            self.resources.append("<%s>" % tag)
        if tag == "img":
            self.images.append(a)
        if tag == "table":
            self._table = a.get("id", "")
            self.tables[self._table] = []
        if tag == "tr":
            self._row = {"key": a.get("data-key"), "cells": [], "value": None}
        if tag in ("td", "th"):
            self._cell = ""
            if tag == "td" and self._row is not None and "data-value" in a:
                self._row["value"] = a["data-value"]
        if tag == "p" and a.get("id") == "verdict":
            self._verdict = {"class": a.get("class", ""), "text": ""}

    def handle_endtag(self, tag):
        if self._stack:
            self._stack.pop()
        if tag in ("td", "th") and self._row is not None and self._cell is not None:
            self._row["cells"].append(self._cell.strip())
            self._cell = None
        if tag == "tr" and self._row is not None:
            if self._table is not None:
                self.tables[self._table].append(self._row)
            self._row = None
        if tag == "table":
            self._table = None
        if tag == "p" and self._verdict is not None:
            self.verdict = self._verdict
            self._verdict = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data
        if self._verdict is not None:
            self._verdict["text"] += data
        if data.strip() and "style" not in self._stack and "script" not in self._stack and "title" not in self._stack:
            self.texts.append(data.strip())

    def handle_comment(self, data):
        pass


def chromium(binary, extra, url, profile, netlog):
    command = [binary, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--disable-extensions", "--user-data-dir=" + profile, "--host-resolver-rules=MAP * ~NOTFOUND",
               "--log-net-log=" + netlog, "--window-size=1280,1024", "--hide-scrollbars",
               "--virtual-time-budget=3000"] + extra + [url]
    return subprocess.run(command, capture_output=True, timeout=180)


def page_requests(netlog):
    """The URLs of the requests the NetLog says were made for a page (an initiator other than 'not an origin')."""
    try:
        log = json.load(open(netlog))
    except (OSError, ValueError) as error:
        fail("cannot read Chromium's NetLog: %s" % error)
        return []
    names = {number: name for name, number in log["constants"]["logEventTypes"].items()}
    found = []
    for event in log.get("events", []):
        params = event.get("params", {})
        if names.get(event.get("type")) == "URL_REQUEST_START_JOB" and "url" in params:
            if params.get("initiator", "not an origin") != "not an origin":
                found.append(params["url"])
    return found


def json_at(report, pointer):
    value = report
    for part in pointer.split("/")[1:]:
        part = part.replace("~1", "/").replace("~0", "~")
        if isinstance(value, list):
            value = value[int(part)]
        elif isinstance(value, dict) and part in value:
            value = value[part]
        else:
            raise KeyError(pointer)
    return value


def same(value, text):
    if isinstance(value, bool):
        return text == ("true" if value else "false")
    if value is None:
        return text == "null"
    if isinstance(value, (int, float)):
        try:
            return float(text) == float(value) or (math.isnan(float(value)) and text == "n/a")
        except ValueError:
            return False
    if isinstance(value, str):
        return text == value
    return json.loads(text) == value


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("chromium")
    parser.add_argument("page")
    parser.add_argument("report")
    parser.add_argument("--expect", choices=["good", "bad"], required=True)
    parser.add_argument("--screenshot")
    parser.add_argument("--min-images", type=int, default=1)
    args = parser.parse_args()

    source = open(args.page, encoding="utf-8").read()
    report = json.load(open(args.report))
    static = PageParser()
    static.feed(source)
    for resource in static.resources:
        fail("the page names an external resource: " + resource)

    # Every picture decodes to the size the page gives it and is not blank.
    if len(static.images) < args.min_images:
        fail("%d pictures, expected at least %d" % (len(static.images), args.min_images))
    for number, image in enumerate(static.images):
        src = image.get("src", "")
        name = "picture %d (%s)" % (number + 1, image.get("alt", ""))
        if not src.startswith("data:image/png;base64,"):
            fail(name + ": not an inlined PNG")
            continue
        try:
            width, height, channels, rows = decode_png(base64.b64decode(src[len("data:image/png;base64,"):],
                                                                        validate=True))
        except ValueError as error:
            fail(name + ": does not decode: " + str(error))
            continue
        if str(width) != image.get("width") or str(height) != image.get("height"):
            fail(name + ": %dx%d, but the page says %sx%s" % (width, height, image.get("width"), image.get("height")))
        if blank(width, height, channels, rows):
            fail(name + ": blank")

    with tempfile.TemporaryDirectory() as scratch:
        url = "file://" + os.path.abspath(args.page)
        netlog = os.path.join(scratch, "netlog.json")
        dumped = chromium(args.chromium, ["--dump-dom"], url, os.path.join(scratch, "profile-dom"), netlog)
        if dumped.returncode != 0:
            fail("chromium --dump-dom exited %d: %s" % (dumped.returncode, dumped.stderr.decode()[-400:]))
        for request in page_requests(netlog):
            fail("the page made a network request: " + request)
        shot = args.screenshot or os.path.join(scratch, "screenshot.png")
        taken = chromium(args.chromium, ["--screenshot=" + shot], url, os.path.join(scratch, "profile-shot"),
                         os.path.join(scratch, "netlog-shot.json"))
        if taken.returncode != 0 or not os.path.exists(shot):
            fail("chromium --screenshot failed: " + taken.stderr.decode()[-400:])
        else:
            width, height, channels, rows = decode_png(open(shot, "rb").read())
            if (width, height) != (1280, 1024):
                fail("screenshot is %dx%d, not 1280x1024" % (width, height))
            if blank(width, height, channels, rows):
                fail("the screenshot is blank")

    dom = PageParser()
    dom.feed(dumped.stdout.decode("utf-8", "replace"))
    rows = [row for row in dom.tables.get("summary", []) + dom.tables.get("provenance", []) if row["key"]]
    if len(dom.tables.get("summary", [])) < 3:
        fail("the summary has %d rows" % len(dom.tables.get("summary", [])))
    for row in rows:
        try:
            value = json_at(report, row["key"])
        except (KeyError, IndexError, ValueError):
            fail("summary row %s: the JSON report has no such field" % row["key"])
            continue
        if row["value"] is None or not same(value, row["value"]):
            fail("summary row %s: the page says %r, the JSON report %r" % (row["key"], row["value"], value))
    if "landmarks" in dom.tables:
        residuals = json_at(report, "/constraints/residuals")
        table = dom.tables["landmarks"][1:]
        if len(table) != len(residuals):
            fail("the landmark table has %d rows for %d residuals" % (len(table), len(residuals)))
        for row, residual in zip(table, residuals):
            if float(row["cells"][-1]) != float(residual):
                fail("landmark %s: residual %s on the page, %r in the JSON" % (row["cells"][0], row["cells"][-1],
                                                                             residual))
    if dom.verdict is None:
        fail("no verdict")
    else:
        first = dom.texts[0] if dom.texts else ""
        if first != dom.verdict["text"].strip():
            fail("the first line of the page is %r, not the verdict" % first)
        bad = dom.verdict["text"].startswith(("NOT CONVERGED", "FOLDS", "FAILED"))
        if (args.expect == "bad") != bad or dom.verdict["class"] != args.expect:
            fail("expected a %s verdict, the page says (%s) %r" % (args.expect, dom.verdict["class"],
                                                                   dom.verdict["text"]))
    size = os.path.getsize(args.page)
    print("%s: %d bytes, %d pictures, %d summary rows, verdict %r; %d findings" % (
        args.page, size, len(static.images), len(rows), dom.verdict["text"] if dom.verdict else None, len(FAILURES)))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Checks a `dualspin report --pdf` file: renders every page to a grey image with pdftoppm
(Debian's poppler-utils) and fails when the page count is implausible or a page is blank.

Checks (exit code 1 on any failure, 2 on a usage or environment problem):
1. the file is a PDF and pdftoppm renders it;
2. the page count is between --min-pages and --max-pages (a report of N figures, each kept whole
   on a page with its caption, prints on at least N/4 pages; far more pages than figures and
   tables means the layout broke);
3. no page is blank: at least MIN_INK of each page's pixels are not white (a page that only
   carries a figure's last caption line still has far more than this).

Usage: check_pdf.py PDF --min-pages N --max-pages M
Standard library only (the pages are read as binary PGM).
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

# Resolution of the rendered pages, dpi: enough to see text as ink, small enough to be quick.
DPI = "30"
# Smallest fraction of non-white pixels on a page that is not blank.
MIN_INK = 0.002
# Grey level below which a pixel counts as ink (0 black, 255 white).
INK_LEVEL = 200


def read_pgm(path: str) -> tuple[int, int, bytes]:
    with open(path, "rb") as f:
        data = f.read()
    # Header: P5 <width> <height> <maxval> then one byte per pixel (maxval < 256).
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    if fields[0] != b"P5" or int(fields[3]) > 255:
        raise ValueError(f"{path}: not an 8-bit binary PGM")
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1:pos + 1 + w * h]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("pdf")
    ap.add_argument("--min-pages", type=int, required=True)
    ap.add_argument("--max-pages", type=int, required=True)
    a = ap.parse_args()
    if not shutil.which("pdftoppm"):
        print("check_pdf.py: pdftoppm not found (install Debian's poppler-utils)", file=sys.stderr)
        return 2
    if not os.path.isfile(a.pdf):
        print(f"check_pdf.py: {a.pdf} does not exist", file=sys.stderr)
        return 2
    failures = []
    with open(a.pdf, "rb") as f:
        if f.read(5) != b"%PDF-":
            failures.append("the file is not a PDF")
    with tempfile.TemporaryDirectory() as tmp:
        r = subprocess.run(["pdftoppm", "-gray", "-r", DPI, a.pdf, os.path.join(tmp, "page")],
                           capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            failures.append(f"pdftoppm exited with {r.returncode}: {r.stderr.strip()}")
        pages = sorted(glob.glob(os.path.join(tmp, "page*.pgm")))
        print(f"{len(pages)} pages")
        if not a.min_pages <= len(pages) <= a.max_pages:
            failures.append(f"{len(pages)} pages, expected {a.min_pages} to {a.max_pages}")
        for k, p in enumerate(pages, 1):
            w, h, px = read_pgm(p)
            ink = sum(1 for v in px if v < INK_LEVEL) / max(1, w * h)
            if ink < MIN_INK:
                failures.append(f"page {k} is blank ({100 * ink:.3f} % ink)")
    for f in failures:
        print(f"FAIL: {f}", file=sys.stderr)
    if not failures:
        print(f"PDF check passed: {len(pages)} pages, none blank")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Renders a dualspin report's index.html in headless Chromium and fails when it does not render.

Checks (exit code 1 on any failure, 2 on a usage or environment problem):
1. the page's own render check (an inline script at the end of <body>, see
   crates/report/src/document/html.rs) reports `data-status="ok"`: every <svg> has a nonzero
   bounding box, every text in it prints at 7 pt or more when the figure is scaled to a
   3.5 in journal column, and no error event fired while the page loaded;
2. the number of SVGs the browser laid out equals the number of <svg> elements in the file
   (and is at least --min-figures);
3. Chromium logged no console message at all (the page writes none, so any message is an
   error: an uncaught exception, a failed resource, a CSP violation);
4. a screenshot is written and is a PNG of plausible size (a blank page compresses to a few kB);
5. the page's text is clean (issue 15): every id is unique, no literal backtick, no run of
   spaces, no Rust debug formatting (`Some(`, `Dop853 {`, `Lvlh`, …) and no float noise
   (`0.15000000000000002`) outside the SVG figures, scripts and styles.

Usage: check.py INDEX_HTML --screenshot PNG [--min-figures N]
Standard library only; the Chromium binary is $CHROMIUM or the first of chromium,
chromium-browser, google-chrome on PATH.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
# Time the page may take to load and run its script (virtual time: no wall-clock wait).
VIRTUAL_TIME_MS = "10000"
# Wall-clock limit per Chromium run, s.
TIMEOUT_S = 180
# A rendered page of figures is far larger than this; a blank one is smaller.
MIN_PNG_BYTES = 20_000


def chromium() -> str:
    for name in [os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"]:
        if name and shutil.which(name):
            return shutil.which(name)
    print("check.py: no Chromium found (set $CHROMIUM or install the chromium package)", file=sys.stderr)
    sys.exit(2)


def run(args: list[str]) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as profile:
        cmd = [chromium(), *FLAGS, f"--user-data-dir={profile}", *args]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S)


def console_lines(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if ":CONSOLE" in line]


# What Rust's {:?} formatting and binary float noise look like in text.
DEBUG_FORMS = [r"Some\(", r"\bNone\b", r"\b[A-Z][a-z0-9]+ \{ [a-z_]+:", r"\bLvlh\b",
               r"\bEquatorial\b", r"\b(Positive|Negative) feedback", r"\bPaperEq\d",
               r"\d\.\d*0{9,}\d", r"\d\.\d*9{9,}\d"]


def text_problems(html: str) -> list[str]:
    problems = []
    ids = re.findall(r'\sid="([^"]*)"', html)
    twice = sorted({i for i in ids if ids.count(i) > 1})
    if twice:
        problems.append(f"ids used more than once: {', '.join(twice)}")
    prose = re.sub(r"<(svg|script|style)\b.*?</\1>", "", html, flags=re.S)
    if "`" in prose:
        problems.append("a literal backtick in the text")
    m = re.search(r"\S {2,}\S", prose)
    if m:
        problems.append(f"a run of spaces: {prose[max(0, m.start() - 60):m.end() + 20]!r}")
    for pat in DEBUG_FORMS:
        m = re.search(pat, prose)
        if m:
            problems.append(f"debug formatting or float noise {m.group(0)!r}: "
                            f"{prose[max(0, m.start() - 60):m.end() + 20]!r}")
    return problems


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("index")
    ap.add_argument("--screenshot", required=True)
    ap.add_argument("--min-figures", type=int, default=1)
    a = ap.parse_args()
    path = os.path.abspath(a.index)
    if not os.path.isfile(path):
        print(f"check.py: {path} does not exist", file=sys.stderr)
        return 2
    url = "file://" + path
    failures = []
    with open(path, encoding="utf-8") as f:
        html = f.read()
    n_svg = html.count("<svg")
    if re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html):
        failures.append("the page references a network resource")
    failures.extend(text_problems(html))

    dom = run(["--enable-logging=stderr", "--v=0", f"--virtual-time-budget={VIRTUAL_TIME_MS}", "--dump-dom", url])
    if dom.returncode != 0:
        failures.append(f"chromium --dump-dom exited with {dom.returncode}")
    m = re.search(r'<p id="render-check" data-status="(\w+)">([^<]*)</p>', dom.stdout)
    if not m:
        failures.append("the render-check marker is missing from the DOM (the page's script did not run)")
    else:
        status, text = m.group(1), m.group(2)
        print(f"render check: {status} ({text})")
        if status != "ok":
            failures.append(f"render check failed: {text}")
        else:
            laid_out = int(text.split()[1])
            if laid_out != n_svg:
                failures.append(f"{laid_out} SVGs laid out, {n_svg} in the file")
            if laid_out < a.min_figures:
                failures.append(f"only {laid_out} figures, expected at least {a.min_figures}")
    for line in console_lines(dom.stderr):
        failures.append(f"console message: {line.strip()}")

    shot = os.path.abspath(a.screenshot)
    if os.path.exists(shot):
        os.remove(shot)
    s = run(["--hide-scrollbars", "--window-size=1280,4000", f"--screenshot={shot}", url])
    for line in console_lines(s.stderr):
        failures.append(f"console message (screenshot run): {line.strip()}")
    if not os.path.isfile(shot):
        failures.append("no screenshot written")
    else:
        with open(shot, "rb") as f:
            head = f.read(8)
        size = os.path.getsize(shot)
        print(f"screenshot: {shot} ({size} bytes)")
        if head != b"\x89PNG\r\n\x1a\n":
            failures.append("the screenshot is not a PNG")
        elif size < MIN_PNG_BYTES:
            failures.append(f"the screenshot is only {size} bytes: the page looks blank")

    for f in failures:
        print(f"FAIL: {f}", file=sys.stderr)
    if not failures:
        print(f"browser check passed: {n_svg} figures rendered, no console messages")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

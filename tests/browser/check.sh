#!/usr/bin/env bash
# Browser check: writes a `dualspin report --quick --pdf`, renders its index.html in headless
# Chromium and fails on console messages, figures that do not render, figure text printing
# below 7 pt at column width or unclean text (see
# check.py), then renders the PDF's pages and fails on a blank page or an implausible page
# count (check_pdf.py, needs pdftoppm from poppler-utils).
# Usage: tests/browser/check.sh [SCREENSHOT.png]   (default: target/browser-check/report.png)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="target/browser-check"
rm -rf "$out/report"
mkdir -p "$out"
cargo run --quiet -p dualspin-cli -- report --quick --pdf --out "$out/report"
python3 tests/browser/check.py "$out/report/index.html" \
    --screenshot "${1:-$out/report.png}" --min-figures 41
# 56 figures (with Part 4) and about 20 tables, none cut: at least a page per four figures, and far fewer
# pages than three per figure.
python3 tests/browser/check_pdf.py "$out/report/report.pdf" --min-pages 12 --max-pages 150

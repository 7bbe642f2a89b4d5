#!/usr/bin/env bash
# Browser check: writes a `dualspin report --quick`, renders its index.html in headless
# Chromium and fails on console messages or figures that do not render (see check.py).
# Usage: tests/browser/check.sh [SCREENSHOT.png]   (default: target/browser-check/report.png)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="target/browser-check"
rm -rf "$out/report"
mkdir -p "$out"
cargo run --quiet -p dualspin-cli -- report --quick --out "$out/report"
python3 tests/browser/check.py "$out/report/index.html" \
    --screenshot "${1:-$out/report.png}" --min-figures 41

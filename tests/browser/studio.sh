#!/usr/bin/env bash
# Studio browser check: builds dualspin, drives `dualspin studio` in headless Chromium over the
# DevTools protocol (tests/browser/studio.mjs, Node's built-in WebSocket) and fails on any
# failed check. Screenshots and the exported scenario go to target/browser-check/studio/.
set -euo pipefail
cd "$(dirname "$0")/../.."
# Node's WebSocket client needs Node >= 20.10 (`--experimental-websocket`).
major=$(node -p 'process.versions.node.split(".")[0]')
if [ "$major" -lt 20 ]; then
    echo "tests/browser/studio.sh: Node $(node --version) has no WebSocket client; Node >= 20.10 is needed" >&2
    exit 2
fi
cargo build --quiet -p dualspin-cli
node --experimental-websocket --no-warnings tests/browser/studio.mjs target/debug/dualspin target/browser-check/studio

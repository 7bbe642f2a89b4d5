#!/usr/bin/env bash
# Studio browser check: builds dualspin, drives `dualspin studio` in headless Chromium over the
# DevTools protocol (tests/browser/studio.mjs, Node's built-in WebSocket) and fails on any
# failed check. Screenshots and the exported scenario go to target/browser-check/studio/.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --quiet -p dualspin-cli
node --experimental-websocket --no-warnings tests/browser/studio.mjs target/debug/dualspin target/browser-check/studio

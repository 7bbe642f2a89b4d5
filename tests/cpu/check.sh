#!/usr/bin/env bash
# The CPU guard on real emulated CPUs (qemu-user, Debian's qemu-user; crates/cli/src/cpu.rs):
# on a Nehalem (SSE4.2, no AVX) an x86-64-v3 build of dualspin must print what to do and exit
# with code 2, not die of SIGILL (132, what an unguarded x86-64-v3 binary does there); on a
# Haswell (x86-64-v3) the same binary must run.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ "$(uname -m)" = x86_64 ] || { echo "cpu check: not x86-64, nothing to check"; exit 0; }
command -v qemu-x86_64 >/dev/null 2>&1 || {
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y qemu-user
}
cargo build --quiet -p dualspin-cli
bin=target/debug/dualspin
err=$(mktemp)
trap 'rm -f "$err"' EXIT

set +e
qemu-x86_64 -cpu Nehalem "$bin" --version 2>"$err" >/dev/null
rc=$?
set -e
if [ "$rc" -ne 2 ] || ! grep -q 'built for x86-64-v3 CPUs' "$err" \
    || ! grep -q 'RUSTFLAGS="-C target-cpu=x86-64" cargo build --release' "$err"; then
    echo "cpu check: on an emulated Nehalem, expected exit code 2 and the message, got $rc:"
    cat "$err"
    exit 1
fi
echo "cpu check: Nehalem: exit 2 with the message (as expected)"
# qemu warns (on stderr) about Haswell features TCG does not emulate, none of which dualspin
# uses (PCID, x2APIC, TSX): shown only on failure.
version=$(qemu-x86_64 -cpu Haswell "$bin" --version 2>"$err") || true
case "$version" in
    dualspin\ *) echo "cpu check: Haswell: $version" ;;
    *) echo "cpu check: on an emulated Haswell, --version printed '$version':"; cat "$err"; exit 1 ;;
esac

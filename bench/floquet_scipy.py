"""Floquet exponents of one paper loop at e = 0.2: the scipy peer (the variational equations
integrated by Hairer's DOP853, scipy.integrate.ode, rtol 1e-12, atol 1e-16, QR
re-orthonormalised every h seconds, periods repeated until the QR basis is periodic: the
method of tests/oracles/floquet_paper.py, imported from there) against `dualspin floquet` on
the same case, side by side; prints both times, the ratio and the largest disagreement of
the exponents in units of the issue's tolerance (1e-6 relative or 1e-10 1/s absolute).
Paired runs: --pairs N runs dualspin (one whole process) then the peer, N times alternately,
and prints the median ratio with its min and max.

Run (numpy and scipy in the interpreter; e.g. python3 -m venv /tmp/venv &&
/tmp/venv/bin/pip install numpy scipy):
    cargo build --release -p dualspin-cli
    nice /tmp/venv/bin/python bench/floquet_scipy.py [--loop lateral|longitudinal|directional] [--pairs N]
The lateral loop (8 states, the default) takes the peer 10–30 minutes per run.
"""
import argparse
import importlib.util
import json
import math
import os
import pathlib
import statistics
import subprocess
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("oracle", ROOT / "tests/oracles/floquet_paper.py")
oracle = importlib.util.module_from_spec(spec)
spec.loader.exec_module(oracle)

INTERVAL_S = {"lateral": 0.5, "longitudinal": 2.0, "directional": 2.0}


def disagreement(ours, theirs):
    """Largest distance from an exponent of `ours` to the nearest of `theirs` (imaginary parts
    modulo 2 pi / T), in units of the issue's tolerance (1e-6 relative or 1e-10 1/s)."""
    w = 2.0 * math.pi / oracle.PERIOD_S
    worst = 0.0
    for x in ours:
        errs = []
        for p in theirs:
            p = complex(p.real, p.imag + w * round((x.imag - p.imag) / w))
            errs.append(abs(x - p) / max(1e-6 * abs(p), 1e-10))
        worst = max(worst, min(errs))
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--loop", default="lateral", choices=sorted(INTERVAL_S))
    ap.add_argument("--e", type=float, default=0.2)
    ap.add_argument("--pairs", type=int, default=3,
                    help="paired runs, alternately dualspin then the peer (default 3)")
    args = ap.parse_args()
    binary = os.environ.get("DUALSPIN_BIN", str(ROOT / "target/release/dualspin"))
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}", flush=True)
    cmd = [binary, "floquet", "--loop", args.loop, "--e", str(args.e), "--json"]
    acl, gg, dn = oracle.closed_loop(args.loop, "paper")
    ratios = []
    for pair in range(1, args.pairs + 1):
        t0 = time.perf_counter()
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        ours_s = time.perf_counter() - t0
        ours = [complex(*z) for z in json.loads(out)["cases"][0]["exponents"]]
        load_ours = os.getloadavg()[0]
        t0 = time.perf_counter()
        logs, periods, kint, _ = oracle.floquet(acl, gg, dn, args.e, INTERVAL_S[args.loop])
        peer_s = time.perf_counter() - t0
        theirs = [l / oracle.PERIOD_S for l in logs]
        ratios.append(peer_s / ours_s)
        print(f"pair {pair}: dualspin floquet --loop {args.loop} --e {args.e} {ours_s:.3f} s "
              f"(whole process, load {load_ours:.2f}); scipy DOP853 variational + QR "
              f"({kint} intervals, {periods} periods) {peer_s:.1f} s (load "
              f"{os.getloadavg()[0]:.2f}); ratio {peer_s / ours_s:.0f}x; largest disagreement "
              f"{disagreement(ours, theirs):.3g} of the tolerance", flush=True)
    print(f"ratio over {len(ratios)} pairs: median {statistics.median(ratios):.0f}x "
          f"(min {min(ratios):.0f}x, max {max(ratios):.0f}x)")


if __name__ == "__main__":
    main()

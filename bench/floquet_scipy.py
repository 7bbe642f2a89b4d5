"""Floquet exponents of one paper loop at e = 0.2: the scipy peer (the variational equations
integrated by Hairer's DOP853, scipy.integrate.ode, rtol 1e-12, atol 1e-16, QR
re-orthonormalised every h seconds, periods repeated until the QR basis is periodic: the
method of tests/oracles/floquet_paper.py, imported from there) against `dualspin floquet` on
the same case, side by side; prints both times, the ratio and the largest disagreement of
the exponents in units of the issue's tolerance (1e-6 relative or 1e-10 1/s absolute).

Run (numpy and scipy in the interpreter; e.g. python3 -m venv /tmp/venv &&
/tmp/venv/bin/pip install numpy scipy):
    cargo build --release -p dualspin-cli
    /tmp/venv/bin/python bench/floquet_scipy.py [--loop lateral|longitudinal|directional]
The lateral loop (8 states, the default) takes the peer 10–30 minutes; directional a few.
"""
import argparse
import importlib.util
import json
import math
import os
import pathlib
import subprocess
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("oracle", ROOT / "tests/oracles/floquet_paper.py")
oracle = importlib.util.module_from_spec(spec)
spec.loader.exec_module(oracle)

INTERVAL_S = {"lateral": 0.5, "longitudinal": 2.0, "directional": 2.0}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--loop", default="lateral", choices=sorted(INTERVAL_S))
    ap.add_argument("--e", type=float, default=0.2)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    binary = os.environ.get("DUALSPIN_BIN", str(ROOT / "target/release/dualspin"))
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")

    cmd = [binary, "floquet", "--loop", args.loop, "--e", str(args.e), "--json"]
    best = math.inf
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        best = min(best, time.perf_counter() - t0)
    ours = [complex(*z) for z in json.loads(out)["cases"][0]["exponents"]]
    print(f"dualspin floquet --loop {args.loop} --e {args.e}: {best:.3f} s "
          f"(best of {args.repeats}, whole process)")

    acl, gg, dn = oracle.closed_loop(args.loop, "paper")
    t0 = time.perf_counter()
    logs, periods, kint, _ = oracle.floquet(acl, gg, dn, args.e, INTERVAL_S[args.loop])
    peer = time.perf_counter() - t0
    theirs = [l / oracle.PERIOD_S for l in logs]
    print(f"scipy DOP853 variational + QR ({kint} intervals, {periods} periods): {peer:.1f} s")

    w = 2.0 * math.pi / oracle.PERIOD_S
    worst = 0.0
    for x in ours:
        errs = []
        for p in theirs:
            p = complex(p.real, p.imag + w * round((x.imag - p.imag) / w))
            errs.append(abs(x - p) / max(1e-6 * abs(p), 1e-10))
        worst = max(worst, min(errs))
    print(f"largest disagreement: {worst:.3g} of the tolerance")
    print(f"ratio: {peer / best:.0f}x")


if __name__ == "__main__":
    main()

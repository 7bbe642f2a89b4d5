#!/usr/bin/env python3
"""Paired timing of two commands: ours, peer, ours, peer, ... (issue 16).

Usage:
  python3 bench/paired.py --pairs N --label NAME --ours JSON_ARGV --peer JSON_ARGV
                          [--peer-scale F] [--json OUT]

Each command is run as a whole process (start-up INCLUDED on both sides), alternately, N times
each, wall time by time.perf_counter() around subprocess.run (output discarded; a non-zero exit
aborts). For pair i the ratio is peer_i * F / ours_i (F = --peer-scale, default 1: a peer run
over a shorter span scaled to the full one; the caller says how). Printed: the machine (CPU
model, logical cores), the load average before and after, every pair, and the median of the
paired ratios with its min-max. Also importable: `run_pairs`.

Alternation puts both sides under the same slowly-varying load from other jobs; the median of
the per-pair ratios is robust to one disturbed pair, and the min-max shows the spread. A
ratio of best-of-5 against one peer run (what bench/compare_sim.sh reported before) compares
unlike things.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time


def machine():
    """'N cores, CPU model' from /proc/cpuinfo (Linux) or platform."""
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        import platform

        model = platform.processor() or model
    return f"{os.cpu_count()} logical cores, {model}"


def loadavg():
    try:
        return "%.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "unknown"


def timed(argv):
    t0 = time.perf_counter()
    r = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.stderr.write(r.stderr.decode(errors="replace")[-2000:])
        raise SystemExit(f"command failed (exit {r.returncode}): {' '.join(argv)}")
    return dt


def run_pairs(pairs, ours, peer, peer_scale=1.0, label="", out=sys.stdout):
    """Runs `ours` and `peer` (argv lists) alternately `pairs` times; returns the summary."""
    load0 = loadavg()
    rows = []
    for i in range(pairs):
        t_ours = timed(ours)
        t_peer = timed(peer) * peer_scale
        rows.append((t_ours, t_peer, t_peer / t_ours))
        print(f"  {label} pair {i + 1}/{pairs}: ours {t_ours:.3f} s, peer {t_peer:.3f} s, "
              f"ratio {t_peer / t_ours:.1f}x  (load {loadavg()})", file=out, flush=True)
    ratios = [r[2] for r in rows]
    summary = {
        "label": label,
        "machine": machine(),
        "load_before": load0,
        "load_after": loadavg(),
        "pairs": pairs,
        "startup": "included on both sides (whole processes)",
        "peer_scale": peer_scale,
        "ours_s": [r[0] for r in rows],
        "peer_s": [r[1] for r in rows],
        "ratio_median": statistics.median(ratios),
        "ratio_min": min(ratios),
        "ratio_max": max(ratios),
        "ours_median_s": statistics.median(r[0] for r in rows),
        "peer_median_s": statistics.median(r[1] for r in rows),
    }
    print(f"{label}: median of {pairs} paired ratios {summary['ratio_median']:.1f}x "
          f"(min {summary['ratio_min']:.1f}x, max {summary['ratio_max']:.1f}x); ours median "
          f"{summary['ours_median_s']:.3f} s, peer median {summary['peer_median_s']:.3f} s; "
          f"{summary['machine']}; load {load0} -> {summary['load_after']}; start-up "
          f"included on both sides", file=out, flush=True)
    return summary


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--pairs", type=int, default=5)
    p.add_argument("--label", default="run")
    p.add_argument("--ours", required=True, help="JSON list: argv of our command")
    p.add_argument("--peer", required=True, help="JSON list: argv of the peer's command")
    p.add_argument("--peer-scale", type=float, default=1.0)
    p.add_argument("--json", help="write the summary here")
    a = p.parse_args()
    if a.pairs < 1:
        raise SystemExit("--pairs: expected at least 1")
    s = run_pairs(a.pairs, json.loads(a.ours), json.loads(a.peer), a.peer_scale, a.label)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(s, f, indent=1)


if __name__ == "__main__":
    main()

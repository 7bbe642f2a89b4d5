#!/usr/bin/env python3
"""Side-by-side timing of dualspin's nonlinear dual-spin simulation and Basilisk 2.12.1.

Usage:  python3 bench/nonlinear_basilisk.py [--orbits N] [--pairs P] [--skip-rust] [--skip-basilisk]

1. Installs `bsk==2.12.1` (Basilisk, from PyPI) and numpy into a throw-away venv bench/.venv
   (gitignored) unless it is already there. If the install fails, the pip error is printed and
   only dualspin's timings are reported.
2. Times dualspin: the `nonlinear` criterion bench of dualspin-sim (release build), every
   case once. The open-loop group is the comparable case; the closed-loop group is issue 5's
   target workload.
3. Times Basilisk on the comparable open-loop case, in a subprocess inside the venv: a rigid hub
   with the total inertia J = [[J_x,0,0],[0,I_Y+I_S,I_YZ],[0,I_YZ,J_z]] (docs/physics.md section 3
   dimensional example; Basilisk's balanced wheels expect the hub inertia to include the wheel's
   spin inertia) and one balanced reaction wheel as the rotor (spin axis +Y,
   J_s = I_S = 353.16 kg m^2, 55.0 rpm relative to the hub, zero motor torque: a free rotor),
   point-mass Earth gravity and the gravity-gradient effector, the paper's orbit (period
   7225.67 s, e = 0.2, i = 30 deg, starting at perigee), the body on the LVLH axes with
   omega_BN_B = (1e-3, n0, 0) rad/s. Basilisk's fixed-step RK4 at dt = 0.01 s (its default
   integrator; it also propagates the orbit numerically, dualspin analytically). Only
   ExecuteSimulation() is timed; no recorders are attached to the timed run. A separate 60 s
   run with a recorder measures the nutation frequency as a check of equivalence (dualspin:
   3.8686 rad/s in the body frame).

4. PAIRED (issue 16): P times (default 5), alternately, ours (the open-loop group's criterion
   median, 1 s warm-up, 3 s measurement) and one Basilisk ExecuteSimulation; the ratio of each
   pair, their median and min-max, the machine and the load before and after. Process start-up
   is EXCLUDED on both sides (criterion and ExecuteSimulation time the run alone).

Prints the timings and the paired ratios Basilisk / dualspin.
"""

import argparse
import json
import math
import pathlib
import re
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
VENV = ROOT / "bench" / ".venv"
PY = VENV / "bin" / "python"
PERIOD_S = 7225.67

# docs/physics.md section 3 dimensional example (crates/scenario/src/default.toml).
JX, JZ, IY, IS, IYZ = 548.0559373, 506.5541542, 142.1103752, 353.1572322, 17.54019666
OMEGA_R0 = 5.759474292


def ensure_venv():
    """Returns None if Basilisk imports in the venv, else the reason it does not."""
    if not PY.exists():
        r = subprocess.run([sys.executable, "-m", "venv", str(VENV)], capture_output=True, text=True)
        if r.returncode != 0:
            return f"python3 -m venv failed: {r.stderr.strip()[-500:]}"
    ok = subprocess.run([str(PY), "-c", "import Basilisk, numpy"], capture_output=True)
    if ok.returncode == 0:
        return None
    print("installing bsk==2.12.1 and numpy into bench/.venv ...", flush=True)
    r = subprocess.run([str(PY), "-m", "pip", "install", "-q", "bsk==2.12.1", "numpy"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return f"pip install bsk==2.12.1 failed (exit {r.returncode}): {r.stderr.strip()[-800:]}"
    ok = subprocess.run([str(PY), "-c", "import Basilisk, numpy"], capture_output=True, text=True)
    if ok.returncode != 0:
        return f"bsk installed but does not import: {ok.stderr.strip()[-800:]}"
    return None


UNIT = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def bench_binary():
    """Builds the nonlinear criterion bench (release) and returns its executable."""
    r = subprocess.run(["cargo", "bench", "-p", "dualspin-sim", "--bench", "nonlinear", "--no-run",
                        "--message-format", "json"], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"cargo bench --no-run failed:\n{r.stderr[-2000:]}")
    for line in r.stdout.splitlines():
        try:
            msg = json.loads(line)
        except ValueError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") \
                and msg["target"]["name"] == "nonlinear":
            return msg["executable"]
    sys.exit("cargo bench --no-run: no executable for the nonlinear bench")


def rust_timings(exe, name_filter=None, quick=False):
    """Criterion's median times (s) of the nonlinear bench, by 'group/function' (the in-process
    time of one run: start-up excluded)."""
    cmd = [exe, "--bench"]
    if quick:
        cmd += ["--warm-up-time", "1", "--measurement-time", "3"]
    if name_filter:
        cmd.append(name_filter)
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"the nonlinear bench failed:\n{r.stderr[-2000:]}")
    out = {}
    name = None
    for line in r.stdout.splitlines():
        if line.startswith("accuracy") and not quick:
            print("  " + line)
        m = re.match(r"^(nonlinear_\S+/\S+)\s*$", line.strip())
        if m:
            name = m.group(1)
        m = re.search(r"time:\s+\[\S+ \S+ (\S+) (\S+) \S+ \S+\]", line)
        if m and name:
            out[name] = float(m.group(1)) * UNIT[m.group(2)]
            name = None
    return out


def basilisk_worker(orbits, duration_s=None, record=False):
    import numpy as np
    from Basilisk.architecture import messaging
    from Basilisk.simulation import GravityGradientEffector, reactionWheelStateEffector, spacecraft
    from Basilisk.utilities import (RigidBodyKinematics, SimulationBaseClass, macros, orbitalMotion,
                                    simIncludeGravBody, simIncludeRW)

    dt = 0.01
    t_end = duration_s if duration_s is not None else orbits * PERIOD_S
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("dyn")
    proc.addTask(sim.CreateNewTask("task", macros.sec2nano(dt)))

    sc = spacecraft.Spacecraft()
    sc.ModelTag = "palapa"
    sc.hub.mHub = 690.0
    sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    # Basilisk's balanced-wheel model takes the hub inertia *with* the wheels' spin inertia J_s
    # (its hub equations use I_hub - J_s g g^T), so the spin-axis entry is the total J_y = I_Y + I_S.
    # With the platform-only I_Y here instead, the nutation check gives 3.8540 rad/s, the value of
    # a platform with I_Y - I_S; with I_YZ = 0 (no coupling of the spin-axis inertia) both agree.
    sc.hub.IHubPntBc_B = [[JX, 0.0, 0.0], [0.0, IY + IS, IYZ], [0.0, IYZ, JZ]]

    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    grav.addBodiesTo(sc)
    mu = earth.mu

    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = "gg"
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)

    rw_factory = simIncludeRW.rwFactory()
    rw_factory.create("custom", [0.0, 1.0, 0.0], Js=IS, Omega=OMEGA_R0 * 60.0 / (2.0 * math.pi),
                      u_max=1.0, RWModel=messaging.BalancedWheels)
    rw = reactionWheelStateEffector.ReactionWheelStateEffector()
    rw_factory.addToSpacecraft("rotor", rw, sc)

    a_m = (mu * (PERIOD_S / (2.0 * math.pi)) ** 2) ** (1.0 / 3.0)
    oe = orbitalMotion.ClassicElements()
    oe.a, oe.e, oe.i, oe.Omega, oe.omega, oe.f = a_m, 0.2, math.radians(30.0), 0.0, 0.0, 0.0
    r_n, v_n = orbitalMotion.elem2rv(mu, oe)
    r_n, v_n = np.array(r_n), np.array(v_n)
    z = -r_n / np.linalg.norm(r_n)
    y = np.cross(r_n, v_n)
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    c_ns = np.column_stack([x, y, z])  # S axes in N; B = S at t = 0
    n0 = 2.0 * math.pi / PERIOD_S
    sc.hub.r_CN_NInit = r_n.tolist()
    sc.hub.v_CN_NInit = v_n.tolist()
    sc.hub.sigma_BNInit = RigidBodyKinematics.C2MRP(c_ns.T).tolist()
    sc.hub.omega_BN_BInit = [[1e-3], [n0], [0.0]]

    sim.AddModelToTask("task", grav.spiceObject, 0) if getattr(grav, "spiceObject", None) else None
    sim.AddModelToTask("task", sc, 1)
    sim.AddModelToTask("task", rw, 2)
    sim.AddModelToTask("task", gg, 3)
    rec = None
    if record:
        rec = sc.scStateOutMsg.recorder(macros.sec2nano(dt))
        sim.AddModelToTask("task", rec)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(t_end))
    t0 = time.perf_counter()
    sim.ExecuteSimulation()
    elapsed = time.perf_counter() - t0
    result = {"elapsed_s": elapsed, "steps": round(t_end / dt)}
    if rec is not None:
        w = np.array(rec.omega_BN_B)[:, 0]
        t = np.array(rec.times()) * 1e-9
        peaks = [t[i] for i in range(1, len(w) - 1) if w[i] > w[i - 1] and w[i] >= w[i + 1]]
        result["nutation_rad_s"] = float(2.0 * math.pi * (len(peaks) - 1) / (peaks[-1] - peaks[0]))
    print(json.dumps(result))


def run_basilisk(orbits, check=True):
    def call(*extra):
        r = subprocess.run([str(PY), __file__, "--basilisk-worker", str(orbits), *extra],
                           capture_output=True, text=True)
        if r.returncode != 0:
            return None, r.stderr.strip()[-1500:]
        return json.loads(r.stdout.strip().splitlines()[-1]), None

    result = None
    if check:
        result, err = call("--check")
        if err:
            return None, None, err
    timed, err = call()
    return timed, result, err


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--orbits", type=float, default=10.0)
    ap.add_argument("--skip-rust", action="store_true")
    ap.add_argument("--skip-basilisk", action="store_true")
    ap.add_argument("--basilisk-worker", type=float)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--pairs", type=int, default=5)
    args = ap.parse_args()
    if args.basilisk_worker is not None:
        if args.check:
            basilisk_worker(0, duration_s=60.0, record=True)
        else:
            basilisk_worker(args.basilisk_worker)
        return

    sys.path.insert(0, str(ROOT / "bench"))
    from paired import loadavg, machine

    print(f"machine: {machine()}; load average {loadavg()}")
    exe = None if args.skip_rust else bench_binary()
    if exe:
        print("dualspin: the nonlinear criterion bench, every case once (10 orbits, median) ...",
              flush=True)
        for k, v in rust_timings(exe).items():
            print(f"  {k:55s} {v:8.3f} s")
    if args.skip_basilisk:
        return
    reason = ensure_venv()
    if reason:
        print(f"Basilisk not run: {reason}")
        return
    print(f"Basilisk 2.12.1: open loop, RK4 dt = 0.01 s, {args.orbits:g} orbits", flush=True)
    _, check, err = run_basilisk(0.001)
    if err:
        print(f"Basilisk run failed: {err}")
        return
    print(f"  nutation frequency (60 s check run): {check['nutation_rad_s']:.5f} rad/s "
          "(dualspin: 3.8686)")
    if not exe:
        return
    # Paired: ours (criterion median of the open-loop case, quick settings), Basilisk (one
    # ExecuteSimulation), alternately; both exclude process start-up.
    cases = ["nonlinear_open_loop_10_orbits/dop853_default", "nonlinear_open_loop_10_orbits/rk4_dt0.01"]
    ratios = {c: [] for c in cases}
    load0 = loadavg()
    for i in range(args.pairs):
        ours = rust_timings(exe, "nonlinear_open_loop_10_orbits", quick=True)
        timed, _, err = run_basilisk(args.orbits, check=False)
        if err:
            print(f"Basilisk run failed: {err}")
            return
        bsk = timed["elapsed_s"] * 10.0 / args.orbits
        line = f"  pair {i + 1}/{args.pairs}: Basilisk {bsk:.2f} s ({timed['steps'] / timed['elapsed_s']:,.0f} steps/s)"
        for c in cases:
            ratios[c].append(bsk / ours[c])
            line += f"; {c.split('/')[1]} {ours[c]:.3f} s ({bsk / ours[c]:.1f}x)"
        print(line + f"  (load {loadavg()})", flush=True)
    print(f"\nratio Basilisk / dualspin (10 orbits), median of {args.pairs} pairs (min-max); "
          f"start-up excluded on both sides; {machine()}; load {load0} -> {loadavg()}:")
    for c in cases:
        r = sorted(ratios[c])
        print(f"  {c:55s} {statistics.median(r):8.1f}x ({r[0]:.1f}x-{r[-1]:.1f}x)")


if __name__ == "__main__":
    main()

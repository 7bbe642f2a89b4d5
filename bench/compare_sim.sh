#!/usr/bin/env bash
# Side-by-side timing of dualspin's closed-loop simulation against its peers (issue 4), from a
# fresh machine: it makes its own throw-away venv ($VENV, default bench/.venv, gitignored) with
# numpy, scipy and python-control 0.10.1, builds dualspin in release, runs both sides on the
# same cases and prints the timings and their ratios.
#
#  1. time-invariant: python-control 0.10.1 forced_response, lateral closed loop (Eq. 6,
#     circular orbit), N orbits at dt = 0.01 s, against `dualspin simulate` on the same case
#     (exact discretisation; our time includes process start-up, the metrics of all three
#     angles and JSON output; so does the peer's: python start-up and imports). Target: paired
#     median >= 150x.
#  2. time-varying: scipy solve_ivp DOP853 (rtol 1e-10, atol 1e-14) on the time-varying paper
#     model at e = 0.2 over H orbits (default 10, the full case: about 75 s on a quiet 2-core
#     machine), against dualspin DOP853 (same tolerances) and the periodic hold over 10
#     orbits, both with --metrics-step 1 (the peer only samples the output). With --tv-orbits
#     H < 10 scipy's 10-orbit time is *estimated*: its time per evaluation times the
#     evaluations of dualspin's 10-orbit run (same method, error norm and controller, so the
#     same steps: measured 7,127,241 vs 7,126,677 evaluations); the output says so. Accuracy
#     of both over H (and at most 3000 s) against a tight reference (dualspin DOP853 at rtol
#     1e-13, atol 1e-20; scipy at rtol 1e-13 agrees with it to 2e-14). Target: paired median
#     >= 300x at equal or better accuracy.
#  3. peak memory of a 10-orbit run streaming full-rate CSV (dt = 0.01 s) to disk
#     (/usr/bin/time -v), target < 100 MB. Skipped with --no-memory.
#
# Usage: bench/compare_sim.sh [--ti-orbits N] [--tv-orbits H] [--loop NAME] [--no-memory]
#                              [--pairs P]
# DUALSPIN_BIN selects a prebuilt binary instead of `cargo build --release`. Timings are PAIRED
# (bench/paired.py): P runs of each side (default 5), alternately ours, peer, ours, peer, ...,
# each a whole process (start-up included on both sides); reported: the median of the P
# paired ratios with its min-max, the machine and the load before and after. Results:
# bench/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."

TI_ORBITS=10
TV_ORBITS=10
LOOP=lateral
MEMORY=1
PAIRS=5
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ti-orbits) TI_ORBITS="$2"; shift 2 ;;
    --tv-orbits) TV_ORBITS="$2"; shift 2 ;;
    --loop) LOOP="$2"; shift 2 ;;
    --no-memory) MEMORY=0; shift ;;
    --pairs) PAIRS="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done

VENV="${VENV:-bench/.venv}"
if [[ ! -x "$VENV/bin/python" ]]; then
  echo "creating the venv $VENV" >&2
  python3 -m venv "$VENV"
fi
PY="$VENV/bin/python"
# The venv may exist without the peers (bench/nonlinear_basilisk.py shares it): check imports.
if ! "$PY" -c 'import numpy, scipy, control; assert control.__version__ == "0.10.1"' 2>/dev/null; then
  echo "installing numpy, scipy, control==0.10.1 into $VENV" >&2
  "$VENV/bin/pip" install --quiet numpy scipy control==0.10.1
fi
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
"$PY" -c 'import numpy, scipy, control, sys; print("peers: python", sys.version.split()[0], "numpy", numpy.__version__, "scipy", scipy.__version__, "python-control", control.__version__)'
echo
# DUALSPIN_BIN: a prebuilt binary (else the release build of this tree).
if [[ -z "${DUALSPIN_BIN:-}" ]]; then
  cargo build --release -p dualspin-cli >&2
fi
BIN="${DUALSPIN_BIN:-target/release/dualspin}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
PERIOD=7225.67

# JSON argv of a command, for bench/paired.py.
argv_json() { python3 -c 'import json, sys; print(json.dumps(sys.argv[1:]))' "$@"; }

echo "== 1. time-invariant: $LOOP loop, $TI_ORBITS orbits at dt = 0.01 s"
CORNERS='[[0,1],[0.99,1],[1,-1],[1.99,-1],[2,0]]'
printf 't,value\n0,1\n0.99,1\n1,-1\n1.99,-1\n2,0\n' > "$WORK/doublet.csv"
PEER_TI_ARGS=("$PY" bench/peers_sim.py ti --loop "$LOOP" --orbits "$TI_ORBITS" --dt 0.01 --corners "$CORNERS")
PEER_TI=$("${PEER_TI_ARGS[@]}")
echo "peer (agreement run; wall_s is its forced_response alone): $PEER_TI"
OURS_TI_ARGS=(simulate --loop "$LOOP" --orbits "$TI_ORBITS" --dt 0.01 --input "$WORK/doublet.csv" --json)
"$BIN" "${OURS_TI_ARGS[@]}" > "$WORK/ti.json"
python3 bench/paired.py --pairs "$PAIRS" --label "time-invariant $LOOP, $TI_ORBITS orbits" \
  --ours "$(argv_json "$BIN" "${OURS_TI_ARGS[@]}")" --peer "$(argv_json "${PEER_TI_ARGS[@]}")" \
  --json "$WORK/ti_pairs.json"
"$PY" - "$WORK/ti.json" "$PEER_TI" <<'EOF'
import json, sys
ours = json.load(open(sys.argv[1])); peer = json.loads(sys.argv[2])
phi = ours["angles"]["phi"]
rel = lambda a, b: abs(a - b) / max(abs(b), 1e-300)
print(f"dualspin: {ours['samples']} samples, {ours['integrator']['method']} (target: paired median >= 150x)")
print(f"agreement: phi max|.| {phi['max_abs_deg']:.9e} vs {peer['phi_max_abs_deg']:.9e} deg "
      f"(rel {rel(phi['max_abs_deg'], peer['phi_max_abs_deg']):.1e}); final {phi['final_deg']:.9e} "
      f"vs {peer['phi_final_deg']:.9e} (rel {rel(phi['final_deg'], peer['phi_final_deg']):.1e})")
EOF

echo
echo "== 2. time-varying paper model, $LOOP loop, e = 0.2, i = 30 deg: scipy over $TV_ORBITS orbits, dualspin over 10"
PEER_TV=$("$PY" bench/peers_sim.py tv --loop "$LOOP" --orbits "$TV_ORBITS" --e 0.2 --rtol 1e-10 --atol 1e-14 --every 1 --out "$WORK/scipy.csv")
echo "peer: $PEER_TV"
# Accuracy horizon: scipy's, at most 3000 s (the lateral paper loop grows without bound, so a
# longer horizon only measures the relative error of a huge final state).
H=$(python3 -c "print(min($TV_ORBITS * $PERIOD, 3000.0))")
# --metrics-step 1: like the peer, which only samples the output every 1 s (by default
# dualspin also takes its metrics on a grid resolved to the loop's fastest mode, 0.0116 s here).
COMMON=(simulate --loop "$LOOP" --e 0.2 --i-deg 30 --dt 1 --initial zero --metrics-step 1)
"$BIN" "${COMMON[@]}" --duration "$H" --integrator dop853 --rtol 1e-13 --atol 1e-20 --csv "$WORK/ref.csv" >/dev/null
"$BIN" "${COMMON[@]}" --duration "$H" --integrator magnus4 --csv "$WORK/magnus.csv" >/dev/null
"$BIN" "${COMMON[@]}" --duration "$H" --integrator periodic --csv "$WORK/periodic.csv" >/dev/null
"$BIN" "${COMMON[@]}" --duration "$H" --csv "$WORK/dop.csv" >/dev/null
"$BIN" "${COMMON[@]}" --orbits 10 --integrator dop853 --json > "$WORK/dop10.json"
# Paired: the peer over H orbits, scaled to 10 by evaluations when H < 10 (the estimate below:
# its time per evaluation x dualspin's 10-orbit evaluation count).
SCALE=$(python3 -c 'import json, sys
n10 = json.load(open(sys.argv[1]))["integrator"]["n_rhs"]
p = json.loads(sys.argv[2])
print(1.0 if float(sys.argv[3]) >= 10 else n10 / p["nfev"])' "$WORK/dop10.json" "$PEER_TV" "$TV_ORBITS")
PEER_TV_ARGS=("$PY" bench/peers_sim.py tv --loop "$LOOP" --orbits "$TV_ORBITS" --e 0.2 --rtol 1e-10 --atol 1e-14 --every 1)
python3 bench/paired.py --pairs "$PAIRS" --label "time-varying DOP853, 10 orbits (peer x $SCALE)" \
  --ours "$(argv_json "$BIN" "${COMMON[@]}" --orbits 10)" --peer "$(argv_json "${PEER_TV_ARGS[@]}")" \
  --peer-scale "$SCALE" --json "$WORK/tv_pairs.json"
python3 bench/paired.py --pairs "$PAIRS" --label "time-varying periodic hold, 10 orbits (peer x $SCALE)" \
  --ours "$(argv_json "$BIN" "${COMMON[@]}" --orbits 10 --integrator periodic)" --peer "$(argv_json "${PEER_TV_ARGS[@]}")" \
  --peer-scale "$SCALE" --json "$WORK/tv_per_pairs.json"
"$PY" - "$WORK" "$PEER_TV" "$TV_ORBITS" "$H" <<'EOF2'
import json, sys
import numpy as np
work, peer = sys.argv[1], json.loads(sys.argv[2])
t_dop = json.load(open(f"{work}/tv_pairs.json"))["ours_median_s"]
t_per = json.load(open(f"{work}/tv_per_pairs.json"))["ours_median_s"]
h_orbits, h_acc = float(sys.argv[3]), float(sys.argv[4])
nfev10 = json.load(open(f"{work}/dop10.json"))["integrator"]["n_rhs"]
def ours(name):
    lines = [l for l in open(f"{work}/{name}.csv") if not l.startswith("#")]
    cols = lines[0].strip().split(",")
    v = np.loadtxt(lines[1:], delimiter=",")
    d = {c: v[:, i] for i, c in enumerate(cols)}
    return np.column_stack([d["t_s"], d["p_rad_s"], d["q_rad_s"], d["r_rad_s"],
                            np.radians(d["phi_deg"]), np.radians(d["theta_deg"]), np.radians(d["psi_deg"])])
ref = ours("ref")
sc = np.genfromtxt(f"{work}/scipy.csv", delimiter=",", skip_header=1)[:, :7]
m = min(len(ref), len(sc))
assert np.allclose(sc[:m, 0], ref[:m, 0]), "time grids differ"
scale = np.abs(ref[:m, 1:]).max()
err = lambda run: np.abs(run[:m, 1:] - ref[:m, 1:]).max() / scale
print(f"accuracy over {h_acc:.0f} s (max error / max |state|, plant states every 1 s, vs dualspin DOP853 rtol 1e-13):")
print(f"  scipy DOP853 rtol 1e-10: {err(sc):.2e}")
print(f"  dualspin default (DOP853 rtol 1e-10): {err(ours('dop')):.2e}")
print(f"  dualspin Magnus 4, h = 1 s (on request): {err(ours('magnus')):.2e}")
print(f"  dualspin periodic hold (on request): {err(ours('periodic')):.2e}")
us = 1e6 * peer["wall_s"] / peer["nfev"]
print(f"scipy: {peer['wall_s']:.2f} s for {h_orbits:g} orbits ({peer['nfev']} evaluations, {us:.1f} us each)")
if h_orbits >= 10:
    peer10 = peer["wall_s"] * 10.0 / h_orbits
    how = "measured"
else:
    peer10 = peer["wall_s"] / peer["nfev"] * nfev10
    how = (f"ESTIMATED from {h_orbits:g} orbits: {us:.1f} us per evaluation x {nfev10} evaluations "
           f"(dualspin's 10-orbit count, same controller); linear in time it would be "
           f"{peer['wall_s'] * 10.0 / h_orbits:.1f} s, an underestimate (work per orbit grows)")
print(f"scipy 10 orbits: {peer10:.1f} s ({how})")
print(f"dualspin 10 orbits ({nfev10} evaluations), medians of the pairs above: DOP853 "
      f"{t_dop:.3f} s, periodic hold {t_per:.3f} s (target: paired median >= 300x at equal or better accuracy)")
EOF2

if [[ "$MEMORY" == 1 ]]; then
  echo
  echo "== 3. peak memory, $LOOP loop, 10 orbits, full-rate CSV (dt = 0.01 s)"
  /usr/bin/time -v "$BIN" simulate --loop "$LOOP" --orbits 10 --dt 0.01 --csv "$WORK/full.csv" 2> "$WORK/time.txt" >/dev/null
  grep -E "Maximum resident set size|Elapsed" "$WORK/time.txt"
  ls -l "$WORK/full.csv" | awk '{print "CSV bytes:", $5}'
  rm -f "$WORK/full.csv"
fi

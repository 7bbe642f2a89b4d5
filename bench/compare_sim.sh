#!/usr/bin/env bash
# Side-by-side timing of dualspin's closed-loop simulation against its peers (issue 4):
#
#  1. time-invariant: python-control 0.10.1 forced_response, lateral closed loop (Eq. 6,
#     circular orbit), N orbits at dt = 0.01 s, against `dualspin simulate` on the same case
#     (exact discretisation; our time includes process start-up, the metrics of all three
#     angles and JSON output). Target: >= 100x faster.
#  2. time-varying: scipy solve_ivp DOP853 (rtol 1e-10, atol 1e-14) on the time-varying paper
#     model at e = 0.2 for a shorter horizon H (scipy needs ~300 s for 10 orbits), its time
#     scaled linearly to 10 orbits (the step is stability-limited after the transient, so the
#     work per orbit is constant: check nfev); dualspin runs the full 10 orbits. Accuracy of
#     both over H against a tight reference (dualspin DOP853 at rtol 1e-13, atol 1e-20;
#     agreement of scipy with it is printed too). Target: >= 200x faster at equal or better
#     accuracy.
#  3. peak memory of a 10-orbit run streaming full-rate CSV (dt = 0.01 s) to disk
#     (/usr/bin/time -v), target < 100 MB. Skipped with --no-memory.
#
# Usage: bench/compare_sim.sh [--ti-orbits N] [--tv-orbits H] [--loop NAME] [--no-memory]
# The peers are installed in a throw-away venv ($VENV, default bench/.venv); DUALSPIN_BIN
# selects a prebuilt binary instead of `cargo build --release`.
set -euo pipefail
cd "$(dirname "$0")/.."

TI_ORBITS=10
TV_ORBITS=0.25
LOOP=lateral
MEMORY=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ti-orbits) TI_ORBITS="$2"; shift 2 ;;
    --tv-orbits) TV_ORBITS="$2"; shift 2 ;;
    --loop) LOOP="$2"; shift 2 ;;
    --no-memory) MEMORY=0; shift ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done

VENV="${VENV:-bench/.venv}"
if [[ ! -x "$VENV/bin/python" ]]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet numpy scipy control==0.10.1
fi
PY="$VENV/bin/python"
# DUALSPIN_BIN: a prebuilt binary (else the release build of this tree).
if [[ -z "${DUALSPIN_BIN:-}" ]]; then
  cargo build --release -p dualspin-cli >&2
fi
BIN="${DUALSPIN_BIN:-target/release/dualspin}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
PERIOD=7225.67

# Best wall time of 3 runs of a command, seconds.
best_of_3() {
  local best=""
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N)
    best=$(python3 -c "import sys; a=float(sys.argv[1]); b='$best'; print(a if not b else min(a, float(b)))" "$(python3 -c "print($t1-$t0)")")
  done
  echo "$best"
}

echo "== 1. time-invariant: $LOOP loop, $TI_ORBITS orbits at dt = 0.01 s"
CORNERS='[[0,1],[0.99,1],[1,-1],[1.99,-1],[2,0]]'
printf 't,value\n0,1\n0.99,1\n1,-1\n1.99,-1\n2,0\n' > "$WORK/doublet.csv"
PEER_TI=$("$PY" bench/peers_sim.py ti --loop "$LOOP" --orbits "$TI_ORBITS" --dt 0.01 --corners "$CORNERS")
echo "peer: $PEER_TI"
OURS_TI_ARGS=(simulate --loop "$LOOP" --orbits "$TI_ORBITS" --dt 0.01 --input "$WORK/doublet.csv" --json)
"$BIN" "${OURS_TI_ARGS[@]}" > "$WORK/ti.json"
T_OURS_TI=$(best_of_3 "$BIN" "${OURS_TI_ARGS[@]}")
"$PY" - "$WORK/ti.json" "$PEER_TI" "$T_OURS_TI" <<'EOF'
import json, sys
ours = json.load(open(sys.argv[1])); peer = json.loads(sys.argv[2]); t = float(sys.argv[3])
phi = ours["angles"]["phi"]
rel = lambda a, b: abs(a - b) / max(abs(b), 1e-300)
print(f"dualspin: {t:.3f} s ({ours['samples']} samples, {ours['integrator']['method']}); "
      f"peer {peer['wall_s']:.3f} s; ratio {peer['wall_s'] / t:.0f}x (target >= 100x)")
print(f"agreement: phi max|.| {phi['max_abs_deg']:.9e} vs {peer['phi_max_abs_deg']:.9e} deg "
      f"(rel {rel(phi['max_abs_deg'], peer['phi_max_abs_deg']):.1e}); final {phi['final_deg']:.9e} "
      f"vs {peer['phi_final_deg']:.9e} (rel {rel(phi['final_deg'], peer['phi_final_deg']):.1e})")
EOF

echo
echo "== 2. time-varying paper model, $LOOP loop, e = 0.2: scipy over $TV_ORBITS orbits, dualspin over 10"
PEER_TV=$("$PY" bench/peers_sim.py tv --loop "$LOOP" --orbits "$TV_ORBITS" --e 0.2 --rtol 1e-10 --atol 1e-14 --every 1 --out "$WORK/scipy.csv")
echo "peer: $PEER_TV"
H=$(python3 -c "print($TV_ORBITS * $PERIOD)")
COMMON=(simulate --loop "$LOOP" --e 0.2 --i-deg 30 --dt 1 --initial zero)
"$BIN" "${COMMON[@]}" --duration "$H" --integrator dop853 --rtol 1e-13 --atol 1e-20 --csv "$WORK/ref.csv" >/dev/null
"$BIN" "${COMMON[@]}" --duration "$H" --integrator magnus4 --csv "$WORK/magnus.csv" >/dev/null
"$BIN" "${COMMON[@]}" --duration "$H" --csv "$WORK/dop.csv" >/dev/null
T_MAG=$(best_of_3 "$BIN" "${COMMON[@]}" --orbits 10 --integrator magnus4)
T_DOP=$(best_of_3 "$BIN" "${COMMON[@]}" --orbits 10)
"$BIN" "${COMMON[@]}" --orbits 10 --integrator dop853 --json > "$WORK/dop10.json"
"$PY" - "$WORK" "$PEER_TV" "$T_MAG" "$T_DOP" "$TV_ORBITS" <<'EOF'
import json, sys
import numpy as np
work, peer, t_mag, t_dop, h = sys.argv[1], json.loads(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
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
scale = np.abs(ref[:m, 1:]).max()
err = lambda run: np.abs(run[:m, 1:] - ref[:m, 1:]).max() / scale
assert np.allclose(sc[:m, 0], ref[:m, 0]), "time grids differ"
# Two estimates of scipy's 10-orbit time: linear in the horizon, and per evaluation times the
# evaluations dualspin's DOP853 (same method and tolerances) needs for 10 orbits. The larger
# is used for the ratio only if it is the per-evaluation one (it counts the real work).
peer10_lin = peer["wall_s"] * 10.0 / h
peer10 = peer["wall_s"] / peer["nfev"] * nfev10
print(f"accuracy over {h} orbits (max error / max |state|, plant states, every 1 s, vs dualspin DOP853 rtol 1e-13):")
print(f"  scipy DOP853 rtol 1e-10: {err(sc):.2e}")
print(f"  dualspin default (DOP853 rtol 1e-10): {err(ours('dop')):.2e}")
print(f"  dualspin Magnus 4, h = 1 s (on request): {err(ours('magnus')):.2e}")
print(f"scipy: {peer['wall_s']:.2f} s for {h} orbits ({peer['nfev']} evaluations, {1e6 * peer['wall_s'] / peer['nfev']:.1f} us each)")
print(f"  -> 10 orbits: {peer10_lin:.1f} s (linear in time), {peer10:.1f} s ({nfev10} evaluations, as dualspin's DOP853 needs; used below)")
print(f"dualspin 10 orbits: default DOP853 {t_dop:.3f} s -> {peer10 / t_dop:.0f}x; Magnus 4 {t_mag:.3f} s -> {peer10 / t_mag:.0f}x (target >= 200x)")
print(f"  against the issue's peer figure (302 s, 7.5e6 evaluations): {302 / t_dop:.0f}x (DOP853), {302 / t_mag:.0f}x (Magnus 4)")
EOF

if [[ "$MEMORY" == 1 ]]; then
  echo
  echo "== 3. peak memory, $LOOP loop, 10 orbits, full-rate CSV (dt = 0.01 s)"
  /usr/bin/time -v "$BIN" simulate --loop "$LOOP" --orbits 10 --dt 0.01 --csv "$WORK/full.csv" 2> "$WORK/time.txt" >/dev/null
  grep -E "Maximum resident set size|Elapsed" "$WORK/time.txt"
  ls -l "$WORK/full.csv" | awk '{print "CSV bytes:", $5}'
  rm -f "$WORK/full.csv"
fi

#!/usr/bin/env bash
# Monte Carlo throughput (issue 13): cases per core-second of one-orbit nonlinear cases, the
# parallel efficiency on 2 threads and the memory per worker (no trajectory kept).
#   bench/montecarlo.sh [CASES] [PROFILE] [TARGET]   defaults: 32 cases, release, loop
# TARGET loop: the tuned lateral loop (nominal e = 0.1); system: the complete attitude system
# (`--system`, the paper orbit, one orbit of RK4 at 0.02 s, thruster dispersions).
# Each run starts from an empty result directory, so every case is computed. Memory is the
# process's peak resident set (GNU time); the per-worker figure is the growth from 1 to 2 threads.
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-32}
profile=${2:-release}
target=${3:-loop}
if [ "$profile" = release ]; then
    cargo build --quiet --release -p dualspin-cli
    bin=target/release/dualspin
else
    cargo build --quiet -p dualspin-cli
    bin=target/debug/dualspin
fi
S=$(mktemp -d)
trap 'rm -rf "$S"' EXIT
"$bin" scenario show > "$S/campaign.toml"
if [ "$target" = system ]; then
    # Physical dispersions of the system (every case runs): inertia, rotor rate, initial
    # nutation and attitude, thruster misalignment and impulse error, orbit e around 0.2.
    cat >> "$S/campaign.toml" <<'TOML'
[montecarlo]
seed = 13
[montecarlo.dispersions]
jx_kgm2 = { distribution = "normal", sigma = 15.0 }
rotor_rate_rel_platform_rad_s = { distribution = "uniform", lo = -0.2, hi = 0.2 }
initial_nutation_deg = { distribution = "truncated_normal", sigma = 0.005, lo = 0.0, hi = 0.02 }
initial_roll_deg = { distribution = "normal", sigma = 0.005 }
thruster_misalignment_deg = { distribution = "normal", sigma = 1.0 }
thruster_impulse_error = { distribution = "uniform", lo = -0.05, hi = 0.05 }
e = { distribution = "uniform", lo = -0.01, hi = 0.01 }
TOML
    # One paper orbit of the attitude system.
    args=(montecarlo run --scenario "$S/campaign.toml" --system --orbit paper --orbits 1)
else
    # Dispersions that are all physical (every case runs): inertia, rotor rate, initial
    # nutation and attitude, sensor bias, orbit e around 0.1.
    cat >> "$S/campaign.toml" <<'TOML'
[montecarlo]
seed = 13
[montecarlo.dispersions]
jx_kgm2 = { distribution = "normal", sigma = 15.0 }
rotor_rate_rel_platform_rad_s = { distribution = "uniform", lo = -0.2, hi = 0.2 }
initial_nutation_deg = { distribution = "truncated_normal", sigma = 0.02, lo = 0.0, hi = 0.05 }
initial_roll_deg = { distribution = "normal", sigma = 0.01 }
sensor_bias = { distribution = "normal", sigma = 1e-7 }
e = { distribution = "uniform", lo = -0.05, hi = 0.05 }
TOML
    # One orbit of the tuned lateral loop, nominal e = 0.1.
    args=(montecarlo run --scenario "$S/campaign.toml" --orbits 1 --design tuned --e 0.1)
fi
measure() { # threads cases -> "wall_s cpu_s maxrss_kb computed"
    rm -rf "$S/out"
    RAYON_NUM_THREADS=$1 /usr/bin/time -f "%e %U %S %M" -o "$S/time" "$bin" "${args[@]}" --cases "$2" --out "$S/out" > "$S/stdout" 2> /dev/null
    read -r wall user sys rss < "$S/time"
    computed=$(grep -o '[0-9]* cases computed' "$S/stdout" | cut -d' ' -f1)
    echo "$wall $(echo "$user + $sys" | bc) $rss $computed"
}
# The set-up (scenario, tuner, nominal study) alone: a campaign of one case.
read -r w0 c0 m0 n0 <<< "$(measure 1 1)"
read -r w1 c1 m1 n1 <<< "$(measure 1 "$cases")"
read -r w2 c2 m2 n2 <<< "$(measure 2 "$cases")"
run=$("$bin" montecarlo merge "$S/out" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["summary"]["run"])')
echo "$target: cases $cases ($run run, the rest rejected and not run), profile $profile, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "set-up + 1 case: wall $w0 s, CPU $c0 s, peak RSS $((m0 / 1024)) MB"
echo "1 thread : wall $w1 s, CPU $c1 s, peak RSS $((m1 / 1024)) MB"
echo "2 threads: wall $w2 s, CPU $c2 s, peak RSS $((m2 / 1024)) MB"
python3 - "$run" "$cases" "$w0" "$c0" "$w1" "$c1" "$w2" "$m1" "$m2" <<'PY'
import sys
run, cases, w0, c0, w1, c1, w2, m1, m2 = int(sys.argv[1]), int(sys.argv[2]), *map(float, sys.argv[3:])
print(f"throughput: {(cases - 1) / (c1 - c0):.2f} cases per core-second ({run} of {cases} run; CPU of N cases minus the 1-case run)")
print(f"parallel efficiency on 2 threads: {(w1 - w0) / (2 * (w2 - w0)) * 100:.0f} % (case time on 1 thread / 2 x case time on 2, set-up wall removed)")
print(f"memory per worker: {(m2 - m1) / 1024:.1f} MB (peak RSS growth from 1 to 2 threads); process {m1 / 1024:.0f} MB")
PY

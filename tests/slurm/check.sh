#!/usr/bin/env bash
# The real engine: a single-node Slurm on localhost (munged, slurmctld, slurmd, set up as in
# /work/shared/docs/slurm-local.md) runs the script of `dualspin montecarlo slurm` as a 4-task
# array plus its dependent merge job; the merged table must equal a single-process run of the
# same campaign byte for byte. Only the daemons this script started are stopped, by PID. If a
# Slurm controller already answers (`scontrol ping`), it is used and left alone.
# Short on purpose: 24 cases of 0.05 orbit (about a minute with the set-up).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
cargo build --quiet -p dualspin-cli
bin=$root/target/debug/dualspin

S=$(mktemp -d)
started=()
cleanup() {
    # Stop what this script started, newest first, by PID.
    for ((i = ${#started[@]} - 1; i >= 0; i--)); do
        kill "${started[i]}" 2>/dev/null || true
    done
    # Wait for them to exit (they write their state on the way out) before removing it.
    for pid in "${started[@]}"; do
        for _ in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.2
        done
    done
    rm -rf "$S" || true
}
trap cleanup EXIT

if ! scontrol ping >/dev/null 2>&1; then
    if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
        apt-get update
        DEBIAN_FRONTEND=noninteractive apt-get install -y slurm-wlm munge
    fi
    H=$(hostname -s)
    mkdir -p "$S"/{spool,state,log} /run/munge
    [ -s /etc/munge/munge.key ] || dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key
    chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
    chmod 400 /etc/munge/munge.key
    mkdir -p /etc/slurm
    cat > /etc/slurm/slurm.conf <<CONF
ClusterName=local
SlurmctldHost=$H
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmUser=root
ReturnToService=2
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmdSpoolDir=$S/spool
StateSaveLocation=$S/state
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
NodeName=$H CPUs=$(nproc) RealMemory=$(( $(free -m | awk '/Mem:/{print $2}') - 1024 )) State=UNKNOWN
PartitionName=debug Nodes=$H Default=YES MaxTime=INFINITE State=UP
CONF
    # munged: started here unless one already runs (its PID file names a live process).
    mpid=/run/munge/munged.pid
    if ! { [ -s "$mpid" ] && kill -0 "$(cat "$mpid")" 2>/dev/null; }; then
        su -s /bin/sh munge -c /usr/sbin/munged
        sleep 1
        started+=("$(cat "$mpid")")
    fi
    /usr/sbin/slurmctld
    sleep 2
    started+=("$(cat "$S/slurmctld.pid")")
    /usr/sbin/slurmd
    sleep 3
    started+=("$(cat "$S/slurmd.pid")")
    sinfo
fi

"$bin" scenario show > "$S/campaign.toml"
cat tests/slurm/dispersions.toml >> "$S/campaign.toml"
# CI's size; MC_CASES, MC_ORBITS, MC_DESIGN, MC_TASKS run a bigger campaign the same way, and
# MC_SYSTEM=1 a campaign of the attitude system (--system; its span must exceed the 600 s
# transient, so MC_ORBITS defaults to 0.1 of the paper orbit there).
if [ "${MC_SYSTEM:-0}" = 1 ]; then
    campaign=(--scenario "$S/campaign.toml" --cases "${MC_CASES:-24}" --orbits "${MC_ORBITS:-0.1}"
        --system --orbit paper)
else
    campaign=(--scenario "$S/campaign.toml" --cases "${MC_CASES:-24}" --orbits "${MC_ORBITS:-0.05}"
        --design "${MC_DESIGN:-paper}")
fi
"$bin" montecarlo slurm "${campaign[@]}" --tasks "${MC_TASKS:-4}" --out "$S/array" --binary "$bin" > "$S/array.sh"
mkdir -p "$S/array"
job=$(sbatch --parsable "$S/array.sh")
echo "submitted array job $job"
for _ in $(seq 240); do
    [ -z "$(squeue -h 2>/dev/null)" ] && [ -s "$S/array/merged.parquet" ] && break
    sleep 1
done
if [ ! -s "$S/array/merged.parquet" ]; then
    echo "the array or its merge did not finish:" >&2
    squeue >&2 || true
    cat "$S"/array/*.out >&2 || true
    exit 1
fi
ls "$S/array"
test "$(ls "$S"/array/shard-*.parquet | wc -l)" = "${MC_TASKS:-4}"
cat "$S/array/summary.txt"

"$bin" montecarlo run "${campaign[@]}" --out "$S/local"
"$bin" montecarlo merge "$S/local" > /dev/null
cmp "$S/array/merged.parquet" "$S/local/merged.parquet"
echo "slurm: the 4-task array's merged table equals the single-process one byte for byte"

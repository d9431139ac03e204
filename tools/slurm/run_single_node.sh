#!/usr/bin/env bash
# A single-node Slurm on this machine (Debian's slurm-wlm with munge), then the same
# 4-shard study as tools/hq/test_hq.py through the plan of `rockfrag study --plan slurm`:
# the shard job array, the merge job that depends on it, and a byte-for-byte comparison
# with the unsharded run. Needs root (apt-get, the daemons). Not run by CI; its result is
# recorded in BENCHMARKS.md.
#
# Usage: tools/slurm/run_single_node.sh [PATH/TO/rockfrag]
set -euo pipefail
cd "$(dirname "$0")/../.."
exe=$(realpath "${1:-target/debug/rockfrag}")
work=$(mktemp -d /tmp/rockfrag-slurm-XXXXXX)
cleanup() {
    scancel --user="$(id -un)" >/dev/null 2>&1 || true
    pkill -x slurmd >/dev/null 2>&1 || true
    pkill -x slurmctld >/dev/null 2>&1 || true
    pkill -x munged >/dev/null 2>&1 || true
    rm -rf "$work"
}
trap cleanup EXIT

if ! command -v slurmctld >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024) - 1024}' /proc/meminfo)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=rockfrag
SlurmctldHost=${host}
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmUser=root
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=${host} CPUs=${cpus} RealMemory=${mem} State=UNKNOWN
PartitionName=main Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown -R munge:munge /etc/munge /run/munge 2>/dev/null || true
chmod 400 /etc/munge/munge.key
runuser -u munge -- munged --force 2>/dev/null || munged --force
slurmctld
slurmd
for _ in $(seq 1 30); do
    sinfo -h -o %T 2>/dev/null | grep -q idle && break
    sleep 1
done
sinfo

# The same study as the HyperQueue test: 300 cases on the FEMA P695 records.
"$exe" study --print-default-config \
    | sed 's/n_bridges: 320/n_bridges: 150/' \
    | sed 's/(count: 456, low: 0.8, high: 1.2), (count: 184, low: 1.25, high: 2.5)/(count: 100, low: 0.8, high: 1.2), (count: 200, low: 1.25, high: 2.5)/' \
    | sed 's/motions: PaperLike(near_fault: 600, far_field: 600, embedded: true, seed: 20201215)/motions: FemaP695/' \
    | sed 's/bootstrap: 500/bootstrap: 20/; s/mc_samples: 1000000/mc_samples: 10000/' > "$work/c.ron"
t0=$(date +%s)
"$exe" study --quiet --config "$work/c.ron" --out "$work/full"
t1=$(date +%s)
"$exe" study --config "$work/c.ron" --out "$work/slurm" --plan slurm --shards 4 --cpus-per-task 1
bash "$work/slurm/plan/submit.sh"
for _ in $(seq 1 600); do
    [ -z "$(squeue -h)" ] && break
    sleep 1
done
t2=$(date +%s)
sacct -n -X -o JobID,JobName,State,Elapsed 2>/dev/null || true
for f in cases.csv summary.json report.md motions.csv; do
    cmp "$work/full/$f" "$work/slurm/$f"
done
echo "slurm: 4 shards of $(($(wc -l < "$work/slurm/cases.csv") - 1)) cases and the merge, byte-identical to the unsharded run; unsharded $((t1 - t0)) s, Slurm $((t2 - t1)) s"

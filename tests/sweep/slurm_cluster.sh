#!/bin/sh
# A one-node Slurm cluster of its own (private munge key and socket, loopback ports, state in a
# temporary directory), a sweep submitted through tools/sweep/slurm.sh as a 3-task job array plus
# its dependent report job, and the merged report checked against the same sweep run unsharded.
# Needs root and Debian's slurm-wlm (munge comes with it): `make test-slurm` installs both.
# Leaves nothing running: the daemons are stopped on every exit.
set -eu
exe=${1:-build/$(uname -m | sed -e 's/^aarch64$/arm64/' -e 's/^armv7l$/armhf/')/bin/experiments}
[ "$(id -u)" = 0 ] || { echo "slurm_cluster: needs root (slurmd runs jobs as their user)" >&2; exit 2; }
for b in munged slurmctld slurmd sbatch sinfo; do
  command -v $b >/dev/null || { echo "slurm_cluster: $b not found (apt-get install slurm-wlm)" >&2; exit 2; }
done
tmp=$(mktemp -d /tmp/soccer-slurm-XXXXXX)
cleanup() {
  for p in slurmd slurmctld munged; do
    [ -f "$tmp/$p.pid" ] || continue
    pid=$(cat "$tmp/$p.pid"); kill "$pid" 2>/dev/null || continue
    n=0; while kill -0 "$pid" 2>/dev/null && [ $n -lt 50 ]; do sleep 0.2; n=$((n + 1)); done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT INT TERM
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/out"
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 2>/dev/null; chmod 400 "$tmp/munge.key"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.sock" --pid-file="$tmp/munged.pid" \
       --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed"
host=$(hostname -s)
cat > "$tmp/slurm.conf" <<CONF
ClusterName=soccertest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=soccer Nodes=$host Default=YES MaxTime=60 State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld; slurmd
i=0
until sinfo -h -o %T 2>/dev/null | grep -q idle; do
  i=$((i + 1)); [ $i -le 30 ] || { echo "slurm_cluster: the node did not come up"; tail -5 "$tmp"/slurm*.log; exit 1; }
  sleep 1
done
sweep="--random 9 --seed 21 --gain 0.7:1.3 --render-scale 2"
# shellcheck disable=SC2086
"$exe" $sweep --no-pictures --no-progress -j 2 > "$tmp/whole.txt"
sh tools/sweep/slurm.sh -n 3 -d "$tmp/out" -b "$exe" -- $sweep
i=0
until [ -s "$tmp/out/report.txt" ] && ! squeue -h | grep -q .; do
  i=$((i + 1)); [ $i -le 180 ] || { echo "slurm_cluster: no report after 180 s"; squeue; tail -5 "$tmp"/slurm*.log; exit 1; }
  sleep 1
done
strip() { grep -v -e '^simulated ' -e '^bench: ' -e '^merged ' "$1"; }
strip "$tmp/out/report.txt" > "$tmp/report.strip"
if strip "$tmp/whole.txt" | cmp -s - "$tmp/report.strip"; then
  echo "slurm_cluster: a 3-task job array and its report job on a one-node cluster: the report equals the unsharded run's"
  tail -n 1 "$tmp/out/report.txt"
else
  echo "slurm_cluster: the merged report differs from the unsharded run's:"
  strip "$tmp/whole.txt" | diff - "$tmp/report.strip" || true
  exit 1
fi

#!/usr/bin/env bash
# Runs a tiny experiment through SLURM with the Snakemake workflow's generic cluster mode, on a
# one-node cluster started on this machine, and compares its results.csv with `experiment run`'s
# (every column but the timing ones). Needs root: it installs Debian's slurm-wlm and munge when
# they are missing and starts munged, slurmctld and slurmd, which it always stops again.
# Not part of the test suite, which must not depend on starting daemons (docs/experiments.md).
#
#   scripts/test-slurm.sh [BUILD_BIN_DIR]     # default build/release/bin
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$(cd "${1:-$root/build/release/bin}" && pwd)"
epobvh="$bin/epobvh"
[ -x "$epobvh" ] || { echo "test-slurm: no $epobvh: build first" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "test-slurm: must run as root (apt-get, munged)" >&2; exit 2; }
[ -x /usr/bin/snakemake ] || { echo "test-slurm: /usr/bin/snakemake missing (scripts/setup.sh)" >&2; exit 2; }

missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "test-slurm: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

tmp="$(mktemp -d /tmp/epobvh-slurm.XXXXXX)"
chmod 755 "$tmp"
pids=()
stop() {
  local status=$?
  # slurmd and slurmctld before munged, which they authenticate with.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ $status -ne 0 ]; then
    echo "test-slurm: FAILED; logs:" >&2
    tail -n 20 "$tmp"/log/* >&2 2>/dev/null || true
  fi
  rm -rf "$tmp"
  exit $status
}
trap stop EXIT INT TERM

# munged as the munge user, on its own socket, so that no munged of the system is disturbed.
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
fi
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key
mkdir -p "$tmp/munge" "$tmp/log" "$tmp/state" "$tmp/spool" "$tmp/work"
chown munge:munge "$tmp/munge"
chmod 711 "$tmp/munge"
socket="$tmp/munge/munge.socket"
runuser -u munge -- /usr/sbin/munged --foreground --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || { echo "test-slurm: munged did not start" >&2; exit 1; }

# This machine's CPUs and memory, as slurmd sees them (a node configured with more is drained).
hw="$(slurmd -C | head -n 1)"
cpus="$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$hw")"
memory="$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$hw")"
export SLURM_CONF="$tmp/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=epobvh-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
NodeName=epobvh1 NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=epobvh1 Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N epobvh1 -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.2
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || { echo "test-slurm: the node is not up" >&2; exit 1; }
echo "test-slurm: one-node cluster up ($cpus CPUs, $memory MB)"

cd "$tmp/work"
cat >tiny.toml <<'TOML'
[[scene]]
spec = "builtin:room?tris=800&seed=3"
[[scene]]
spec = "builtin:tilted?tris=600&seed=1"
[[rays]]
type = "diffuse"
count = 800
[[builder]]
name = "sah"
max_leaf = [2, 8]
[[builder]]
name = "median"
TOML
"$epobvh" experiment run tiny.toml --out run --threads 1 >/dev/null 2>&1
/usr/bin/snakemake -s "$root/experiments/workflow/Snakefile" --jobs 4 \
  --cluster "sbatch -c {threads} --mem {resources.mem_mb} -o $tmp/log/job-%j.out" \
  --config experiment=tiny.toml out=slurm epobvh="$epobvh" -- slurm/results.csv \
  >"$tmp/log/snakemake.log" 2>&1
jobs="$(grep -c 'Submitted batch job' "$tmp/log/snakemake.log" || true)"

/usr/bin/python3 - run/results.csv slurm/results.csv <<'PY'
import csv, sys
def rows(path):
    with open(path, newline="") as f:
        return [{k: v for k, v in r.items() if not k.endswith("_s")} for r in csv.DictReader(f)]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
if a != b or not a:
    sys.exit(f"test-slurm: results differ ({len(a)} and {len(b)} rows)")
print(f"test-slurm: {len(a)} rows, all columns but the timings equal to experiment run's")
PY
echo "test-slurm: ok ($jobs jobs ran through SLURM: the plan and one per cell)"

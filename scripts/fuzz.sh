#!/usr/bin/env bash
# Builds the fuzz preset and runs every libFuzzer target of fuzz/ (or the ones named) for SECONDS
# each, then prints per target the seconds it ran (less than SECONDS when it stopped at a crash),
# the executions, the coverage and the crashes. Exits 1 if any
# target found a crash (or a leak, a timeout, an out-of-memory), 2 on a usage or build error.
#
#   scripts/fuzz.sh SECONDS [TARGET...]
#
# Environment: FUZZ_PARALLEL=N runs N targets at once (default 1); FUZZ_NICE=N runs them under
# nice -n N (default 0); FUZZ_SEED=N fixes libFuzzer's random seed (default: a new one each run),
# so that a run from the same corpus tries the same inputs in the same order. The corpus grows
# across runs in build/fuzz/corpus/TARGET; the seeds are written afresh to build/fuzz/seeds/TARGET
# and every input that once crashed a target, kept in fuzz/regressions/TARGET, is run first; a
# crashing input lands in build/fuzz/crashes/TARGET/ and its log in build/fuzz/logs/TARGET.log.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -lt 1 ] || ! [[ "$1" =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ]; then
  echo "usage: scripts/fuzz.sh SECONDS [TARGET...]" >&2
  exit 2
fi
seconds=$1
shift
all=(obj ply gltf gzip bvh rays config ray_spec camera builtin)
targets=("${@:-${all[@]}}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz: unknown target '$t' (${all[*]})" >&2; exit 2; }
done

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
bash scripts/setup.sh >/dev/null
if ! { cmake --preset fuzz && cmake --build --preset fuzz -j"$(nproc)"; } >"$scratch/build.log" 2>&1; then
  cat "$scratch/build.log" >&2
  echo "fuzz: the fuzz preset does not build" >&2
  exit 2
fi

dir=build/fuzz
rm -rf "$dir/seeds"
"$dir/fuzz/fuzz_make_seeds" "$dir/seeds"
mkdir -p "$dir/logs"

# One target: its log, and a line "target seconds runs cov features corpus crashes" for the table.
run_one() {
  local t=$1
  local corpus=$dir/corpus/$t crashes=$dir/crashes/$t log=$dir/logs/$t.log
  mkdir -p "$corpus" "$crashes" "$scratch/$t"
  local inputs=("$corpus" "$dir/seeds/$t")
  [ -d "fuzz/regressions/$t" ] && inputs+=("fuzz/regressions/$t")
  local before after rc=0 t0=$SECONDS
  before=$(find "$crashes" -type f | wc -l)
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: a reader must not allocate for
  # a size it has not checked against the file.
  TMPDIR=$scratch/$t LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp nice -n "${FUZZ_NICE:-0}" "$dir/fuzz/fuzz_$t" \
    -max_total_time="$seconds" -seed="${FUZZ_SEED:-0}" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$crashes/" "${inputs[@]}" >"$log" 2>&1 || rc=$?
  after=$(find "$crashes" -type f | wc -l)
  local runs cov ft
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  local found=$((after - before))
  [ "$rc" -eq 0 ] || [ "$found" -gt 0 ] || found=1  # died without an artifact: still a finding
  echo "$t $((SECONDS - t0)) ${runs:-0} ${cov:-0} ${ft:-0} $(find "$corpus" -type f | wc -l) $found" \
    >"$scratch/$t.result"
}
export -f run_one
export dir seconds scratch

printf '%s\n' "${targets[@]}" | xargs -P "${FUZZ_PARALLEL:-1}" -I{} bash -c 'run_one {}'

printf '%-10s %8s %12s %6s %8s %7s %8s\n' target seconds runs cov features corpus crashes
failed=0
for t in "${targets[@]}"; do
  read -r name secs runs cov ft corpus found <"$scratch/$t.result"
  printf '%-10s %8s %12s %6s %8s %7s %8s\n' "$name" "$secs" "$runs" "$cov" "$ft" "$corpus" "$found"
  if [ "$found" -gt 0 ]; then
    failed=1
    echo "  -> see $dir/logs/$t.log and $dir/crashes/$t/" >&2
  fi
done
exit "$failed"

#!/usr/bin/env bash
# The test command of the README and of CI: set up, build, run every test through ctest.
# Tests that need ../shared/scenes skip cleanly when it is absent.
#
#   scripts/test.sh [--ci] [CTEST ARGS...]
#
# --ci (what .ci/run passes) adds two stages after the release suite: the debug preset (ASan and
# UBSan) is built and its suite run without the longest tests, which the release suite has just
# run; then every fuzz target runs for 20 seconds from its seeds and its past crashes, with a fixed
# random seed so that CI tries the same inputs on every run (scripts/fuzz.sh; the exploring runs
# are the long ones of docs/reliability.md). The time of each stage is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi

# Over 10 s each under the sanitizers (docs/reliability.md has the measured times).
long_under_sanitizers='EpoBuilder\.(ValidOnEveryBuiltinSceneInEveryMode|MaxRefsCapsTheReferences'
long_under_sanitizers+='|SameTreeForAnyThreadCount|SpatialPriceRationsTheReferences'
long_under_sanitizers+='|UnsplittingSavesReferences)|Sbvh\.(SameTreeForOneAndTwoThreads'
long_under_sanitizers+='|ValidWithinTheCapAndBetterThanSahOnTiltedWalls)'
long_under_sanitizers+='|EmbreeBuilderShared\.SponzaDabrovic|EmbreeAgreement\.EveryBuilderOnBuiltinScenes'
long_under_sanitizers+='|Lookahead\.(ValidInEveryModeAndSameForOneAndTwoThreads|DepthOneIsTheGreedyBuilderOfTheSameCost)'
long_under_sanitizers+='|Reinsertion\.ValidAndNeverWorseOnEveryInput'
# Estimated from their release times (1-2 s each, 10-20 times that under the sanitizers).
long_under_sanitizers+='|Collapse\.NeverWorseThanGreedyOnBuiltTrees|EmbreeAgreement\.WideTreesOnBuiltinScenes'

timings=()
start=$SECONDS
report() {
  [ "$ci" -eq 1 ] || return 0
  echo "test: stage times (wall)"
  printf '  %s\n' "${timings[@]}"
  echo "  total $((SECONDS - start)) s"
}
trap report EXIT
stage() {
  local name=$1 t0=$SECONDS
  shift
  "$@"
  timings+=("$(printf '%-34s %5d s' "$name" $((SECONDS - t0)))")
}

stage "release: set up and build" bash scripts/build.sh
stage "release: ctest" ctest --preset release -j"$(nproc)" "$@"
[ "$ci" -eq 1 ] || exit 0

debug_build() {
  cmake --preset debug >/dev/null
  cmake --build --preset debug -j"$(nproc)"
}
stage "debug (ASan+UBSan): build" debug_build
stage "debug (ASan+UBSan): ctest" ctest --preset debug -j"$(nproc)" -E "$long_under_sanitizers" "$@"
stage "fuzz: build and 20 s per target" env FUZZ_PARALLEL="$(nproc)" FUZZ_SEED=1 bash scripts/fuzz.sh 20

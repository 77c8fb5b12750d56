#!/usr/bin/env bash
# Fuzzes the scene reader with libFuzzer (clang, Debian's libclang-rt-14-dev) for a bounded
# time, starting from the corpus: the shipped scenes and every input that once crashed it
# (tests/fuzz_regressions/, which the test suite replays). A new crashing input is copied there
# and the script exits 1.   usage: scripts/fuzz.sh [SECONDS=60]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
./scripts/install-deps.sh --full
cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_STANDARD=20 >/dev/null
cmake --build build-fuzz -j "$(nproc)"
rm -rf build-fuzz/corpus build-fuzz/crashes
mkdir -p build-fuzz/corpus build-fuzz/crashes
cp cases/*.toml build-fuzz/corpus/
cp tests/fuzz_regressions/crash-* build-fuzz/corpus/
# -rss_limit_mb: the scene reader of a 4 kB input has no business with more; -timeout: nor
# with more than a few seconds.
./build-fuzz/crownsph_scene_fuzz build-fuzz/corpus -max_total_time="$seconds" -max_len=4096 \
  -rss_limit_mb=2048 -timeout=10 -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 \
  || true
shopt -s nullglob
found=0
for f in build-fuzz/crashes/*; do
  cp "$f" "tests/fuzz_regressions/$(basename "$f")"
  echo "fuzz: crash input kept: tests/fuzz_regressions/$(basename "$f")" >&2
  found=1
done
if [ "$found" = 1 ]; then
  echo "fuzz: the scene reader crashed; the inputs above reproduce it (ctest replays them)" >&2
  exit 1
fi
echo "fuzz: no crash in ${seconds} s"

#!/usr/bin/env bash
# Fuzzes the scene reader with libFuzzer (clang, Debian's libclang-rt-14-dev) for a bounded
# time, seeded with the shipped scenes. Crashing inputs are copied to tests/fuzz_regressions/,
# which the test suite replays.   usage: scripts/fuzz.sh [SECONDS=60]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then apt-get install -y -q $missing; fi
cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_STANDARD=20 >/dev/null
cmake --build build-fuzz -j "$(nproc)"
mkdir -p build-fuzz/corpus build-fuzz/crashes
rm -f build-fuzz/crashes/*
cp cases/*.toml build-fuzz/corpus/
./build-fuzz/crownsph_scene_fuzz build-fuzz/corpus -max_total_time="$seconds" -max_len=4096 \
  -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 || true
shopt -s nullglob
for f in build-fuzz/crashes/*; do
  cp "$f" "tests/fuzz_regressions/$(basename "$f")"
  echo "crash input kept: tests/fuzz_regressions/$(basename "$f")"
done

#!/usr/bin/env bash
# The README's second command: install what is missing, build with warnings as errors, run the
# whole GoogleTest suite through ctest, then the sweep engine's tests (pytest, tests/python/).
#
#   ./scripts/test.sh          the quick suite and the sweep tests (~2 min after the build)
#   ./scripts/test.sh --full   what CI runs (.ci/run): the quick suite, then the suite again
#                              built with AddressSanitizer and UndefinedBehaviorSanitizer, then
#                              60 s of fuzzing the scene reader from its corpus (~15 min)
set -euo pipefail
cd "$(dirname "$0")/.."
full=0
case "${1:-}" in
  "") ;;
  --full) full=1 ;;
  *) echo "usage: scripts/test.sh [--full]" >&2; exit 1 ;;
esac
./scripts/install-deps.sh $([ "$full" = 1 ] && echo --full)
log=$(mktemp)
trap 'rm -f "$log"' EXIT

# Two tests at a time, one OpenMP thread each: the 2-core machine is not oversubscribed.
# (The thread-independence tests set their own thread counts.)
suite() {
  local dir=$1
  shift
  (cd "$dir" && OMP_NUM_THREADS=1 ctest -j 2 --output-on-failure "$@") | tee -a "$log"
}

# With MPI (CROWNSPH_MPI): the suite then runs the MPI tests too (mpirun -np 2 and 3); the
# sanitizer build below is built without it, so both builds are tested.
./scripts/build.sh -DCROWNSPH_WERROR=ON -DCROWNSPH_MPI=ON
suite build
# The sweep engine of compare/ (Dask): once, against the release binary in build/.
/usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python | tee -a "$log"
[ "$full" = 1 ] || exit 0

echo "== the suite under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/)"
# -O1: a third less build time than -O2 for the same checks. No -Werror: GCC 12 warns
# falsely inside its own AVX-512 headers when sanitizing.
cmake -S . -B build-asan -DCROWNSPH_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g" \
  -DCROWNSPH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$(nproc)"
# Without the disc at R/d0 = 23 held for 24 ms: 34 s in the first build, ten to twenty times that
# sanitized (it ran past ctest's 600 s beside two other runs), and no code of its own: the
# pairwise form's passes run sanitized in the square drop's test and the Rhs.Pairwise* tests.
# Likewise the coarse disc with the Wendland kernel (8 s, 60 ms of the same passes): the Kernel.*
# tests run Wendland's code sanitized. And the dam break to t sqrt(g/H) = 7 and the vortex to 2 s
# (6 s each): their shifting, generalised walls and probes run sanitized in the Shifting*,
# GeneralisedWalls*, Probes* and Robustness.* tests, the vortex's code in TaylorGreenVortexDecays*.
# And the ERK tables' orders on the axisymmetric drop (20 runs, 0.5 s each, several times that
# sanitized): the same tables run sanitized in the plane, the axisymmetric code in pc's order
# test and the Axisymmetric.* tests.
suite build-asan -E '^(Validation\.(PairwiseSurfaceTensionHoldsADiscAtTheLaplacePressure|WendlandKernelHoldsTheCoarseDiscAtTheLaplacePressure|DamBreakWallPressureMatchesBuchner|TaylorGreenAmplitudeWithAndWithoutShifting)|Tables/ErkOrder\.FixedStepConvergesAtDesignOrderAxisymmetric/.*)$'

echo "== fuzzing the scene reader for 60 s (build-fuzz/)"
./scripts/fuzz.sh 60

# One closing line for the whole run: the tests of both suites, the sweep tests, and the fuzzer
# as one more.
passed=$(grep -oE '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$log" |
  awk '{t += $NF; f += $4} END {print t - f}')
swept=$(grep -oE '^[0-9]+ passed' "$log" | awk '{t += $1} END {print t + 0}')
echo "full: $((passed + swept + 1)) passed, 0 failed"

#!/usr/bin/env bash
# The README's second command (and CI's): install what is missing, build with warnings as
# errors, run the whole GoogleTest suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh -DCROWNSPH_WERROR=ON
cd build
# Two tests at a time, one OpenMP thread each: the 2-core machine is not oversubscribed.
# (The thread-independence test sets its own thread counts.)
OMP_NUM_THREADS=1 ctest -j 2 --output-on-failure

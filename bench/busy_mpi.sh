#!/usr/bin/env bash
# Case 2 at D/20 to 2 ms: 2 processes against 1 process on 1 or 2 threads, idle and beside one
# busy process (a shell loop); wall times, 3 repetitions each (docs/performance.md, "Over processes").
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
S="--set output.end_time=2e-3 --set output.interval=1e-3"; B=build/crownsph
t(){ /usr/bin/time -f "%e" "$@" > /dev/null 2>/tmp/t.err; tail -1 /tmp/t.err; }
for load in idle busy; do
  if [ $load = busy ]; then (timeout 600 sh -c 'while :; do :; done' &); sleep 1; fi
  for rep in 1 2 3; do
    echo "$load 1p1t $(OMP_NUM_THREADS=1 t $B run cases/paper_case2_coarse.toml --out /tmp/b3 --overwrite $S)"
    echo "$load 1p2t $(OMP_NUM_THREADS=2 t $B run cases/paper_case2_coarse.toml --out /tmp/b1 --overwrite $S)"
    echo "$load 2p1t $(OMP_NUM_THREADS=1 t mpirun -np 2 $B run cases/paper_case2_coarse.toml --out /tmp/b2 --overwrite $S)"
  done
  [ $load = busy ] && pkill -f "while :; do :; done"
done

#!/usr/bin/env bash
# `mpirun -np 2 crownsph run SCENE` gives the answer of `crownsph run SCENE` (pc): the same
# steps, and the same bits in the final state (crownsph diff: every difference 0; so too for the
# whole scene to 7 ms, docs/running.md). Usage: mpi_cli.sh CROWNSPH MPIEXEC SCENE
set -euo pipefail
crownsph=$1 mpiexec=$2 scene=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sets=(--set output.end_time=1e-3 --set output.interval=2.5e-4
      --set 'probe=[{name = "axis", at = [0.0, 0.0]}]' --set output.probe_interval=1e-4)
"$crownsph" run "$scene" --out "$dir/one" "${sets[@]}" > "$dir/one.log"
"$mpiexec" --oversubscribe -np 2 "$crownsph" run "$scene" --out "$dir/two" "${sets[@]}" \
  > "$dir/two.log"
grep -q '"processes": 2' "$dir/two/summary.json" || { echo "not a 2-process run"; exit 1; }
steps() { grep -o '"steps": [0-9]*' "$1/summary.json"; }
[ "$(steps "$dir/one")" = "$(steps "$dir/two")" ] || { echo "steps differ"; exit 1; }
"$crownsph" diff "$dir/one" "$dir/two" | tee "$dir/diff.txt"
awk '$1 == "position" || $1 == "velocity" || $1 == "density" { bad = bad || $3 != 0 }
     END { exit bad }' "$dir/diff.txt"
# The probe rows at the same step times; each reading the sum of the processes' shares, so equal
# to rounding (1e-9 of the reading, or 1e-9 Pa).
[ "$(wc -l < "$dir/one/probes.csv")" = 12 ] || { echo "not 11 probe rows"; exit 1; }
paste -d, "$dir/one/probes.csv" "$dir/two/probes.csv" | awk -F, 'NR > 1 {
  d = $2 - $4; if (d < 0) d = -d; a = $2 < 0 ? -$2 : $2
  if ($1 != $3 || d > 1e-9 * (a + 1)) { print "probe row " NR ": " $0; bad = 1 } }
  END { exit bad }'

# More processes than slabs that hold fluid (the elliptical drop at d0 = 0.2 m: 80 particles in
# about 10 lattice columns): bad input, exit 2, one line naming the option, no run started.
ellipse="$(dirname "$scene")/elliptical_drop.toml"
set +e
"$mpiexec" --oversubscribe -np 16 "$crownsph" run "$ellipse" --out "$dir/many" \
  --set resolution.d0=0.2 --set output.end_time=5e-4 > "$dir/many.log" 2>&1
status=$?
set -e
[ "$status" = 2 ] || { echo "exit $status, not 2"; cat "$dir/many.log"; exit 1; }
[ "$(grep -c '^error: .*mpirun -np 16: .*run on fewer processes' "$dir/many.log")" = 1 ] ||
  { echo "not one error line"; cat "$dir/many.log"; exit 1; }
[ ! -e "$dir/many/summary.json" ] || { echo "a run was started"; exit 1; }

#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the default scene (paper
# case 2, coarse) and draw its final state. Skips the run when its results are up to date.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=cases/paper_case2_coarse.toml
out=runs/paper_case2_coarse
./scripts/install-deps.sh
./scripts/build.sh
if [ -f "$out/summary.json" ] && grep -q '"status": "finished"' "$out/summary.json" \
   && [ "$out/summary.json" -nt build/crownsph ] && [ "$out/summary.json" -nt "$scene" ]; then
  echo "crownsph: $out is up to date (delete it to run again)"
else
  ./build/crownsph run "$scene" --out "$out" --overwrite
fi
/usr/bin/python3 compare/plot_frame.py "$out" --field p --out "$out/final.png"
echo "crownsph: results in $out/ (particles.h5, particles.xdmf for ParaView, diagnostics.csv, summary.json, final.png)"

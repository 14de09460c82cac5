#!/usr/bin/env bash
# Regenerates the charts of docs/figures.md from the patches (run from the repository root).
set -euo pipefail
pb() { cargo run --release -q -- "$@"; }
out=docs/figures
pb run patches/fig4-baseline.yaml --plot $out/fig5-baseline.png --csv $out/fig5-baseline.csv
pb run patches/fig4-baseline.yaml --plot $out/fig5-baseline-strips.png --layout strips
pb run patches/fig4-baseline.yaml --mod patches/mods/frictionless.yaml --plot $out/fig9-frictionless.png
pb run patches/fig4-baseline.yaml --mod patches/mods/frictionless.yaml --mod patches/mods/fig10-viscous-damping.yaml --set a33=0.005 --plot $out/fig11-frictionless-a33-0.005.png
pb run patches/fig4-baseline.yaml --mod patches/mods/fig10-viscous-damping.yaml --set a33=0.12 --plot $out/fig12-a33-0.12.png
pb run patches/fig4-baseline.yaml --mod patches/mods/fig10-moving-stream.yaml --plot $out/fig10-moving-stream.png
pb run patches/fig4-as-communicated.yaml --t-end 1 --plot $out/as-communicated.png --layout strips

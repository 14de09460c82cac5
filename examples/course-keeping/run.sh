#!/usr/bin/env bash
# Runs the three course-keeping cases on the same disturbance and compares them: one table, one chart.
# From the repository root: bash examples/course-keeping/run.sh [OUT.png]
set -euo pipefail
cd "$(dirname "$0")"
out=${1:-course-keeping.png}
case "$out" in /*) ;; *) out="$OLDPWD/$out" ;; esac
cargo run --release -q -- compare ideal.yaml gear.yaml gear-damped.yaml \
  --pen psi --pen delta --pen gear_on \
  --title "Course keeping on one disturbance: ideal rudder, Figure 4 gear, Figure 10 damped gear" \
  --plot "$out"

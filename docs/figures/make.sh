#!/usr/bin/env bash
# Regenerates the charts and schematics of docs/figures.md from the patches (run from the repository root).
set -euo pipefail
pb() { cargo run --release -q -- "$@"; }
out=docs/figures
m=patches/mods
pb run patches/fig4-baseline.yaml --plot $out/fig5-baseline.png --csv $out/fig5-baseline.csv
pb run patches/fig4-baseline.yaml --plot $out/fig5-baseline-strips.png --layout strips
pb run patches/fig4-baseline.yaml --mod $m/frictionless.yaml --plot $out/fig9-frictionless.png
pb run patches/fig4-baseline.yaml --mod $m/frictionless.yaml --mod $m/fig10-viscous-damping.yaml --set a33=0.005 --plot $out/fig11-frictionless-a33-0.005.png
# Figure 12 as captioned: a33 = 0.12 with T_F = 0.
pb run patches/fig4-baseline.yaml --mod $m/frictionless.yaml --mod $m/fig10-viscous-damping.yaml --set a33=0.12 --plot $out/fig12-frictionless-a33-0.12.png
pb run patches/fig4-baseline.yaml --mod $m/fig10-moving-stream.yaml --plot $out/fig10-moving-stream.png
# The first duplication: pots 10 and 11 as sent, against the baseline; the sign error of the written eq. 7, alone and with them.
pb compare patches/fig4-baseline.yaml patches/fig4-as-communicated.yaml --pen theta_dot --pen p_l --pen z \
  --title "Pots 10 and 11 as communicated (K6 alone, gain 20) against the corrected baseline" --plot $out/as-communicated.png
pb compare $out/eq7-corrected-pots.yaml $out/eq7-pots-as-sent.yaml --t-end 0.45 --sample 0.002 \
  --pen theta_dot --pen p_l --pen theta \
  --title "Eq. 7 as written (Q = −A·ẏ + K6·Ṗ_L): on the corrected pots, and on the pots as communicated" --plot $out/eq7-as-written.png
# The hold: eq. 9's creep over 65 s, and Karnopp's stick against it (zoom.yaml only clips two extra pens).
pb compare patches/fig4-baseline.yaml --mod $out/zoom.yaml --t-end 65 --pen theta --pen theta_dot_hold --pen y_gap --pen p_l --pen z \
  --title "65 s after a 35° order: the stuck rudder creeps at just under ε = 0.01 °/s (eq. 9), until y passes y_max at 61 s" --plot $out/creep-65s.png
pb compare patches/fig4-baseline.yaml $out/karnopp.yaml --mod $out/zoom.yaml --t-end 60 --pen theta --pen theta_dot_hold --pen y_gap --pen p_l \
  --title "Eq. 9 (rate frozen in the stick band) against Karnopp's stick (rate held at zero)" --plot $out/karnopp-vs-eq9.png
# Chapter IV: the uncompensated ram and the second-order spool against the baseline.
pb compare patches/fig4-baseline.yaml $out/uncompensated-actuator.yaml $out/servovalve-second-order.yaml --pen theta --pen theta_dot --pen p_l \
  --title "Chapter IV: the uncompensated ram (φ = 2) and the second-order spool (ω = 100 rad/s) against the baseline" --plot $out/chapter-iv.png
# The patch board (docs/figures.md, "The patch board"): Figure 4, and the Figure 10 and 16 mods highlighted on it.
pb draw patches/fig4-baseline.yaml --out $out/fig4-schematic.svg
pb draw patches/fig4-baseline.yaml --out $out/fig4-schematic.png
pb draw patches/fig4-baseline.yaml --mod $m/fig10-viscous-damping.yaml --out $out/fig10-schematic.svg
pb draw patches/fig4-baseline.yaml --mod $m/fig16-still-water-drag.yaml --out $out/fig16-schematic.svg
pb draw patches/fig4-baseline.yaml --mod $m/fig10-viscous-damping.yaml --out $out/fig10-schematic.png
pb draw patches/fig4-baseline.yaml --mod $m/fig16-still-water-drag.yaml --out $out/fig16-schematic.png
# Phase portrait of the baseline: θ̇ against θ.
pb run patches/fig4-baseline.yaml --xy theta:theta_dot --plot $out/fig5-phase.png
pb run patches/fig4-baseline.yaml --xy theta:p_l --plot $out/fig5-theta-pl.png
pb run examples/textbook/van-der-pol.yaml --xy x:v --plot $out/van-der-pol-phase.png
pb run examples/textbook/lorenz.yaml --xy x:z --xy x:y --plot $out/lorenz-phase.png
# The search for the damping level (docs/figures.md, "Sweeping a33"): a33 from 0 to 0.12 with the Figure 10 mod.
sweep=$(mktemp -d)
pb sweep patches/fig4-baseline.yaml --mod patches/mods/fig10-viscous-damping.yaml --vary a33=0:0.12:7 \
    --pen theta --pen theta_dot --pen p_l --out "$sweep" --plot $out/sweep-a33.png \
    --title "Figure 10: the search for the damping level — a33 from 0 to 0.12 on the baseline"
cp "$sweep/summary.csv" $out/sweep-a33-summary.csv
# The same family's θ̇ over the slew, each lane zoomed to the members' own range.
pb sweep patches/fig4-baseline.yaml --mod patches/mods/fig10-viscous-damping.yaml --vary a33=0:0.12:7 \
    --pen theta_dot --pen p_l --t-end 3 --zoom --plot $out/sweep-a33-zoom.png \
    --title "Figure 10: the slew's first overshoot as a33 grows (lanes zoomed to the family)"
rm -r "$sweep"

mod: zoom
title: "zoomed pens for the hold: θ̇ within ±0.05 °/s, y_max − y within 0.5 in"
description: |
  For the charts of docs/figures.md only: two limiters that clip what the recorder draws, so
  that a lane shows the hold instead of the slew. They feed nothing; the patch is unchanged.
add:
  zoom_w: {kind: limiter, input: int25, lo: -0.005, hi: 0.005, description: "θ̇n clipped to ±0.05 °/s"}
  gap_y:  {kind: summer, inputs: [sum_y, ref_neg], description: "1 − yn: how far y is short of y_max"}
  zoom_y: {kind: limiter, input: gap_y, lo: 0, hi: 0.03, description: "(y_max − y)/y_max clipped to 0.51 in"}
pens:
  - {id: theta_dot_hold, label: "dθ/dt, clipped to ±0.05", signal: zoom_w, full_scale: 10, unit: deg/s}
  - {id: y_gap, label: "y_max − y, clipped to 0.51", signal: zoom_y, full_scale: 17, unit: in}

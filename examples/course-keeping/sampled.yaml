mod: sampled
title: The controller sampled every Δt = 0.01 s, as in the paper
description: |
  Sample-holds on the yaw error and the yaw rate: the S-surface sees them as the paper's
  digital controller does, once per control step, instead of continuously.
inputs:
  control_step: {default: 0.01, unit: s, description: Δt}
add:
  e_sampled: {kind: sample_hold, input: yaw_err, period: control_step}
  r_sampled: {kind: sample_hold, input: int_r, period: control_step}
set:
  ctl: {error: e_sampled, rate: r_sampled*-1}

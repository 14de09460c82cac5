patch: lag
title: First-order lag — τ·ẋ = u − x, τ = 0.5 s; run repetitively with u stepped
description: |
  The simplest loop: an integrator with its own output fed back. From rest, a step u gives
  x = u·(1 − e^(−t/τ)). The mode-control panel's repetitive operation shows the family of
  responses at once:
  `patchboard run examples/textbook/lag.yaml --rep-op 3 --op-time 2 --step u=0.2,0.5,0.8`.
inputs:
  u: {default: 0.2, description: the step}
components:
  u: {kind: command, input: u}
  x: {kind: integrator, inputs: [u*-2, x*2]}                      # ẋ = 2(u − x)
pens:
  - {id: x, label: x, signal: x, full_scale: 1, unit: "1"}
run: {t_end: 2, dt: 0.001, sample: 0.01}

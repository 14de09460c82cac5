patch: lorenz
title: Lorenz system — σ = 10, ρ = 28, β = 8/3, time-scaled ten times slower
description: |
  ẋ = σ(y − x), ẏ = x(ρ − z) − y, ż = xy − βz from (1, 1, 1). Machine units X = x/25,
  Y = y/30, Z = z/50; `time_scale: 10` runs the machine ten times slower than the problem so
  that every coefficient fits a pot on a gain-1 or gain-10 input. Chaotic: tests/textbook.rs
  holds the run to an independent integration over the first 5 s.
inputs:
  sigma: {default: 10}
  rho: {default: 28}
  beta: {default: 2.6666666666666665}
time_scale: 10
components:
  xz: {kind: multiplier, inputs: [X, Z]}
  xy: {kind: multiplier, inputs: [X, Y]}
  a1: {kind: pot, input: Y, expression: sigma*1.2/100}
  a2: {kind: pot, input: X, expression: sigma/100}
  X: {kind: integrator, inputs: [a1*-10, a2*10], ic: -0.04}      # Ẋ = (σ/10)(1.2Y − X)
  b1: {kind: pot, input: X, expression: rho*25/3000}
  b2: {kind: pot, input: xz, expression: 1250/3000}
  b3: {kind: pot, input: Y, expression: 1/10}
  Y: {kind: integrator, inputs: [b1*-10, b2*10, b3], ic: -0.0333333333333333}
  c1: {kind: pot, input: xy, expression: 15/100}
  c2: {kind: pot, input: Z, expression: beta/10}
  Z: {kind: integrator, inputs: [c1*-10, c2], ic: -0.02}
pens:
  - {id: x, label: x, signal: X, full_scale: 25, unit: "1"}
  - {id: y, label: y, signal: Y, full_scale: 30, unit: "1"}
  - {id: z, label: z, signal: Z, full_scale: 50, unit: "1"}
run: {t_end: 20, dt: 0.001, sample: 0.01}

patch: oscillator
title: Harmonic oscillator — ẍ = −ω²x, ω = π rad/s
description: |
  The classic first program on any analog computer: ẍ = −ω²x with two integrators in a loop
  and an inverter to close it with the right sign. Pots w1 and w2 set ω/10 on gain-10 inputs,
  so x = cos ωt and y = −sin ωt exactly; the tests hold the run to that.
inputs:
  omega: {default: 3.14159265358979, unit: rad/s, description: "angular frequency (at most 10 with gain-10 inputs)"}
components:
  w1: {kind: pot, input: x, expression: omega/10}
  y: {kind: integrator, inputs: [w1*10]}            # y = −∫ω x dt  → −sin ωt
  w2: {kind: pot, input: y, expression: omega/10}
  inv: {kind: inverter, input: w2}                  # +ω sin ωt … as −ω y
  x: {kind: integrator, inputs: [inv*10], ic: -1}   # x = 1 − ∫ω sin ωt dt = cos ωt
pens:
  - {id: x, label: x, signal: x, full_scale: 1, unit: "1"}
  - {id: y, label: y, signal: y, full_scale: 1, unit: "1"}
run: {t_end: 10, dt: 0.001, sample: 0.01}

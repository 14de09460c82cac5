patch: spring-mass-damper-si
title: Mass on a spring — m·ẍ + c·ẋ + k·x = F(t), a 10 N step at 0.5 s
description: |
  The same second-order system in its physical units, scaled for the machine as
  docs/scaling.md does it step by step: m = 2 kg, c = 0.8 N·s/m, k = 50 N/m (ω = 5 rad/s,
  ζ = 0.04). Machine units X = x/(0.5 m), V = −ẋ/(2 m/s) (the integrator's own sign),
  U = F/(10 N). Inverting integrators; every pot on a gain-10 input; one inverter for −X.
  dV/dt = −(5/m·U + c/m·V + k/(4m)·(−X)), dX/dt = −4·V.
inputs:
  F: {default: {steps: [[0.5, 10]]}, unit: N, description: the applied force}
  m: {default: 2.0, unit: kg, description: mass}
  c: {default: 0.8, unit: N·s/m, description: damping}
  k: {default: 50.0, unit: N/m, description: stiffness}
components:
  U: {kind: command, input: F, full_scale: 10, description: "U = F/(10 N)"}
  pf: {kind: pot, input: U, expression: (10/m)/2/10, description: "F/m on U: 10 N a unit, 2 m/s per s a unit of V"}
  pc: {kind: pot, input: V, expression: (c/m)/10, description: "c/m: V reads its own scale"}
  pk: {kind: pot, input: nX, expression: (k/m)*(0.5/2)/10, description: "k/m, x's 0.5 m to V's 2 m/s"}
  V: {kind: integrator, inputs: [pf*10, pc*10, pk*10], description: "V = −ẋ/(2 m/s)"}
  pv: {kind: pot, input: V, expression: (2/0.5)/10, description: "V's 2 m/s to X's 0.5 m"}
  X: {kind: integrator, inputs: [pv*10], description: "X = x/(0.5 m)"}
  nX: {kind: inverter, input: X}
pens:
  - {id: x, label: x, signal: X, full_scale: 0.5, unit: m}
  - {id: v, label: ẋ, signal: V, full_scale: 2, unit: m/s, invert: true}
run: {t_end: 10, dt: 0.001, sample: 0.01}

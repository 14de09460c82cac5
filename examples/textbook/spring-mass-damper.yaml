patch: spring-mass-damper
title: Spring–mass–damper — ẍ + 2ζω·ẋ + ω²·x = ω²·u, a step of u
description: |
  The second-order system of every textbook, a step response from rest. x is in metres of a
  1 m full scale; w = −ẋ/ω (so that |w| stays within full scale). The pots carry ω/10 and
  2ζω/10 on gain-10 inputs. The closed form x = u·(1 − e^(−ζωt)(cos ω_d t + ζ/√(1−ζ²)·sin ω_d t)),
  ω_d = ω√(1−ζ²), is what tests/textbook.rs holds the run to.
inputs:
  omega: {default: 3.14159265358979, unit: rad/s, description: "natural frequency (at most 10)"}
  zeta: {default: 0.2, description: damping ratio}
  u: {default: {steps: [[0, 0.5]]}, unit: m, description: the step}
components:
  u: {kind: command, input: u}
  pu: {kind: pot, input: u, expression: omega/10}
  px: {kind: pot, input: x, expression: omega/10}
  pw: {kind: pot, input: w, expression: 2*zeta*omega/10}
  w: {kind: integrator, inputs: [pu*10, px*-10, pw*10]}    # ẇ = −ω(u − x) − 2ζω·w
  pv: {kind: pot, input: w, expression: omega/10}
  x: {kind: integrator, inputs: [pv*10]}                   # ẋ = −ω·w
pens:
  - {id: x, label: x, signal: x, full_scale: 1, unit: m}
  - {id: v, label: ẋ, signal: w, full_scale: 3.14159265358979, unit: m/s, invert: true}
run: {t_end: 10, dt: 0.001, sample: 0.01}

patch: van-der-pol
title: Van der Pol oscillator — ẍ = μ(1 − x²)ẋ − x, μ = 1
description: |
  The relaxation oscillator of the valve era, settling onto its limit cycle of amplitude 2.
  Machine units: X = x/2.5, nY = −ẋ/3. Two multipliers make X²·nY. No closed form:
  tests/textbook.rs integrates the equation itself (RK4 at a tenth of the step) and holds the
  run to it.
components:
  m1: {kind: multiplier, inputs: [X, X]}                          # X²
  m2: {kind: multiplier, inputs: [m1, nY]}                        # X²·nY
  nY: {kind: integrator, inputs: [nY*-1, m2*6.25, {from: X, gain: -0.8333333333333334}]}
  X: {kind: integrator, inputs: [nY*1.2], ic: -0.8}               # x(0) = 2
pens:
  - {id: x, label: x, signal: X, full_scale: 2.5, unit: "1"}
  - {id: v, label: ẋ, signal: nY, full_scale: 3, unit: "1/s", invert: true}
run: {t_end: 20, dt: 0.001, sample: 0.01}

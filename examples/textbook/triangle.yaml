patch: triangle
title: Relay triangle-wave generator — an integrator and a relay with hysteresis ±0.8
description: |
  The function generator of every analog laboratory: an integrator ramps at `rate` until a
  relay with hysteresis (+1 above 0.8, −1 below −0.8) reverses it. x is a triangle between
  ±0.8 of period 3.2/rate, starting at 0 and rising; r is the square wave. `peak` tracks x while
  it rises and holds it when the relay reverses: it reads each peak, 0.8.
inputs:
  rate: {default: 0.7, description: "slope of the triangle, machine units per second"}
components:
  r: {kind: relay, input: x, on: 0.8, off: -0.8}
  k: {kind: pot, input: r, expression: rate}
  x: {kind: integrator, inputs: [k]}                    # ẋ = −rate·r
  peak: {kind: track_hold, input: x, control: -r}       # tracks while rising (r = −1)
pens:
  - {id: x, label: x, signal: x, full_scale: 1, unit: "1"}
  - {id: r, label: relay, signal: r, full_scale: 1, unit: "1"}
  - {id: peak, label: peak, signal: peak, full_scale: 1, unit: "1"}
run: {t_end: 20, dt: 0.001, sample: 0.01}

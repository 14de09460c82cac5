patch: pendulum
title: Pendulum at large amplitude — θ̈ = −ω₀²·sin θ from 120°, ω₀ = π rad/s
description: |
  The nonlinear pendulum released at rest from 120°. A sine generator (full scale 180°)
  makes sin θ. Machine units Θ = θ/180°, nΩ = −θ̇/(2π rad/s). Its period is exact:
  T = 2π/(ω₀·AGM(1, cos(θ₀/2))) = 2/AGM(1, ½) s, 1.5 times the small-swing period; a
  comparator on Θ marks each swing through the bottom at T/4, 3T/4, …
components:
  s: {kind: sin, input: Th, full_scale_deg: 180}
  nW: {kind: integrator, inputs: [{from: s, gain: -1.5707963267948966}]}   # d(nΩ)/dt = (π/2)·sin θ
  Th: {kind: integrator, inputs: [nW*2], ic: -0.6666666666666666}          # Θ̇ = −2·nΩ
  bottom: {kind: comparator, input: Th}
pens:
  - {id: theta, label: θ, signal: Th, full_scale: 180, unit: deg}
  - {id: rate, label: θ̇, signal: nW, full_scale: 6.283185307179586, unit: rad/s, invert: true}
run: {t_end: 10, dt: 0.001, sample: 0.01}

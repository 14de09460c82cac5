patch: bouncing-ball
title: Bouncing ball — free fall, and a stiff spring–damper floor switched in below y = 0
description: |
  A ball dropped from 1 m: ḧ = −g in flight; below the floor (h < 0) a spring–damper contact
  acts as well, ḧ = −g − k·h − c·ḣ, with k = 400 s⁻² and c = 4 s⁻¹ (ζ = 0.1, a coefficient of
  restitution of about 0.73). A comparator on −h switches the contact force in.
  Machine units: y = h/(1 m), nv = −ḣ/(10 m/s), a = contact acceleration/(100 m/s²). Each
  piece is linear, so every bounce has a closed form (tests/engine/events.rs), which the run
  is held to. `apex` tracks y while the ball rises and holds each apex height.
components:
  g: {kind: constant, value: -0.981}                    # −g/(10 m/s) per second
  contact: {kind: comparator, input: -y}                # +1 while y < 0
  yc: {kind: switch, control: contact, positive: y}     # y in contact, else ground
  nvc: {kind: switch, control: contact, positive: nv}
  kp: {kind: pot, input: yc, setting: 0.4}              # k·1 m/(100 m/s²) = 4 = 10 × 0.4
  cp: {kind: pot, input: nvc, setting: 0.04}            # c·10 m/s/(100 m/s²) = 0.4 = 10 × 0.04
  a: {kind: summer, inputs: [kp*10, cp*-10]}            # a = −4·y_c + 0.4·nv_c
  nv: {kind: integrator, inputs: [g, a*10]}             # d(nv)/dt = 0.981 − 10·a
  y: {kind: integrator, inputs: [nv*10], ic: -1}        # ẏ = −10·nv, y(0) = 1
  apex: {kind: track_hold, input: y, control: -nv}      # tracks while rising
pens:
  - {id: h, label: h, signal: y, full_scale: 1, unit: m}
  - {id: v, label: ḣ, signal: nv, full_scale: 10, unit: m/s, invert: true}
  - {id: apex, label: apex, signal: apex, full_scale: 1, unit: m}
run: {t_end: 3, dt: 0.001, sample: 0.01}

mod: coulomb_friction
title: "Coulomb friction at the pivot: a torque −Fc·sgn(θ̇)"
physics: "dry friction in the bearing opposes the swing with a constant torque whatever the speed, so the swing decays linearly and stops short"
description: |
  θ̈ gains −fc·tanh(θ̇/ε), fc = Fc/(m L²), ε = W/250 = 0.01 rad/s (a smooth stand-in for sgn,
  as docs/scaling.md §7 suggests). V = −θ̇/W, so T = tanh(250·V) = −tanh(θ̇/ε) and
  dV/dt gains −(fc/W)·T.
inputs:
  fc: {default: 0, range: [0, 1.0], neutral: 0, symbol: fc, unit: "rad/s^2", description: "Coulomb friction torque over m·L²"}
add:
  cf_tanh: {kind: function, input: V, function: tanh, gain: 250}
  pot_cf:  {kind: pot, input: cf_tanh, expression: fc/W}
connect:
  V: [pot_cf]

mod: strut_friction
title: "Strut friction: dry (Coulomb) friction in the damper's seals and the strut's bushes"
physics: "a force of constant size opposes the suspension's motion whatever its speed, so small road inputs are passed to the body as if the suspension were locked"
inputs:
  f_c: {default: 0, range: [0, 300], neutral: 0, symbol: F_c, unit: N, description: "the friction force"}
add:
  sf_dir: {kind: function, function: tanh, gain: 50, input: nDV, description: "−sign(ḋ), smoothed over 0.04 m/s"}
  sf_pot: {kind: pot, input: sf_dir, expression: f_c/4500, description: "F_c/Ffs"}
connect:
  FS: [sf_pot]

mod: coulomb
title: "Coulomb friction on the mass"
physics: "a force of constant size opposes the motion whatever its speed, so the oscillation decays linearly and the mass stops short of F/k"
inputs:
  f_c: {default: 0, range: [0, 2], neutral: 0, symbol: F_c, unit: N, description: "the dry friction force"}
add:
  cf_dir: {kind: function, function: tanh, gain: 50, input: V, description: "sign(V) = −sign(ẋ), smoothed over 2 % of the velocity's scale"}
  cf_pot: {kind: pot, input: cf_dir, expression: f_c/(2*m)/10, description: "F_c/m on the 2 m/s scale"}
connect:
  V: [cf_pot*10]

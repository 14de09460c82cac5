mod: coulomb_friction
title: "Coulomb friction: a constant torque opposes the shaft's motion"
physics: "brushes and seals rub with a torque Tc independent of speed that always opposes the motion, so each swing is braked by a constant torque besides the viscous one"
inputs:
  Tc: {default: 0, range: [0, 0.1], neutral: 0, symbol: T_c, unit: N·m, description: "the dry-friction torque"}
add:
  cf_sgn: {kind: comparator, inputs: [V*-1], description: "+1 while θ' > 0, else −1"}
  cf_pot: {kind: pot, input: cf_sgn, expression: Tc/J*(180/pi)/50/10, description: "Tc/J, rad/s² to 50 °/s a unit, read at gain 10"}
connect:
  V: [cf_pot*-10]

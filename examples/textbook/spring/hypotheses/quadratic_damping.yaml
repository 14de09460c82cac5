mod: quadratic_damping
title: "Aerodynamic (quadratic) damping: a drag growing as the square of the speed"
physics: "a drag force c2·ẋ·|ẋ| opposes the motion beside the viscous one, so large swings decay faster than small ones"
inputs:
  c2: {default: 0, range: [0, 3], neutral: 0, symbol: c₂, unit: N·s²/m², description: "the quadratic drag coefficient"}
add:
  qd_vv: {kind: function, function: x_abs_x, input: V, description: "V·|V|"}
  qd_pot: {kind: pot, input: qd_vv, expression: (2*c2/m)/10, description: "c2·ẋ|ẋ|/m on the machine's scales: ẋ = −2V"}
connect:
  V: [qd_pot*10]

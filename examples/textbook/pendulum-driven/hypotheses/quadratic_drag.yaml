mod: quadratic_drag
title: "Aerodynamic drag: a torque −c2·θ̇·|θ̇|"
physics: "air drag on the bob grows with the square of its speed"
inputs:
  c2: {default: 0, range: [0, 1.0], neutral: 0, symbol: c2, unit: "1/rad", description: "quadratic damping coefficient"}
add:
  qd_sq:  {kind: function, input: V, function: x_abs_x}
  pot_qd: {kind: pot, input: qd_sq, expression: c2*W/10}
connect:
  V: [pot_qd*10]

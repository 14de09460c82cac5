mod: rate_damping_quadratic
title: "Quadratic rate damping: a torque −k·θ̇·|θ̇| (Figure 16)"
description: Drag of the rudders turning in still water, growing with the square of the rate.
inputs:
  rdq_k: {default: 3000, unit: in-lbf/(deg/s)^2, description: drag coefficient k}
add:
  hyp_rdq_sq: {kind: function, function: x_abs_x, input: inv25}
  hyp_rdq: {kind: pot, input: hyp_rdq_sq, expression: rdq_k*theta_dot_max^2/(10*T_Fmax)}
connect:
  sum_td: [hyp_rdq*10]

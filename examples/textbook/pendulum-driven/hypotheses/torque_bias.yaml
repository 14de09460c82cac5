mod: torque_bias
title: "A constant torque bias b on the pendulum"
physics: "the motor or a cable twists the pendulum with a small constant torque besides the commanded one"
inputs:
  b: {default: 0, range: [-0.5, 0.5], neutral: 0, symbol: b, unit: "N·m", description: "constant torque bias"}
add:
  tb_ref: {kind: constant, value: b/(m*L^2*W)/10}
connect:
  V: [tb_ref*10]

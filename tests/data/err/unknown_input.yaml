components:
  int25: {kind: integrator, inputs: [sum1*10]}
  sum1: {kind: summer, inputs: [int52, int25]}
pens:
  - {id: theta_dot, signal: int_25, full_scale: 10, unit: deg/s}

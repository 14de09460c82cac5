# Two summers feeding each other with no integrator between them.
components:
  ref: {kind: constant, value: 0.1}
  sum_a: {kind: summer, inputs: [ref, sum_b]}
  sum_b: {kind: summer, inputs: [pot_a]}
  pot_a: {kind: pot, input: sum_a, setting: 0.5}
  int1: {kind: integrator, inputs: [sum_b]}

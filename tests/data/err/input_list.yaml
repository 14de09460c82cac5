components:
  int1: {kind: integrator, inputs: [pot1*10], ic: 0.5}
  pot1: {kind: pot, input: [int1], setting: 0.5}

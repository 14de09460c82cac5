components:
  ref: {kind: constant, value: 1}
  pot1: {kind: pot, input: ref, setting: 0.5}
  int1: {kind: integrator, inputs: [pot1]}
pens:
  - {id: p1, signal: int1}

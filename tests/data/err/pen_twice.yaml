components:
  ref: {kind: constant, value: 1}
  int1: {kind: integrator, inputs: [ref]}
pens:
  - {id: x, signal: int1}
  - {id: y, signal: ref}
  - {id: x, signal: ref}

components:
  ref: {kind: constant, value: 1}
  pot1: {kind: pot, input: ref, seting: 0.5}
  pot2: {kind: pot, input: ref, setting: 0.5, exact: 1}
  int1: {kind: integrator, inputs: [pot1], limits: [1, -1]}
  f1: {kind: function, function: sqroot, input: ref}

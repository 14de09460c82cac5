components:
  X: {kind: integrator, inputs: [nX], ic: 0.5}
  nX: {kind: inverter, input: Xx}

components:
  cmd: {kind: constant, value: 0.5}
  int1: {kind: integrater, inputs: [cmd]}

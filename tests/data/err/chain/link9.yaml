components:
  c9: {kind: constant, value: 0.10}

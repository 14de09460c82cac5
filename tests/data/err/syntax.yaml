components:
  pot1: {kind: pot, input: cmd, setting: 0.5
  cmd: {kind: constant, value: 0.5}

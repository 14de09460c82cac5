components:
  pot1: {kind: pot, input: ref, setting: 0.5}
  ref: {kind: constant, value: 1}
  pot1: {kind: pot, input: ref, setting: 0.25}

inputs:
  gain: 3.0
components:
  ref: {kind: constant, value: 1}
  pot1: {kind: pot, input: ref, setting: 1.2}
  pot2: {kind: pot, input: ref, expression: gain/2}
  pot3: {kind: pot, input: ref, setting: "0.4"}

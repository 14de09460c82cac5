base: b.yaml
components:
  a: {kind: constant, value: 0.5}

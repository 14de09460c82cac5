base: link7.yaml
components:
  c6: {kind: constant, value: 0.7}

base: link1.yaml
components:
  c0: {kind: constant, value: 0.1}

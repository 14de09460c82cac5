base: link4.yaml
components:
  c3: {kind: constant, value: 0.4}

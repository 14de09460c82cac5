base: link6.yaml
components:
  c5: {kind: constant, value: 0.6}

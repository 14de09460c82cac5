base: link9.yaml
components:
  c8: {kind: constant, value: 0.9}

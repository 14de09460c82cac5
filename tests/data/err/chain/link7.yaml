base: link8.yaml
components:
  c7: {kind: constant, value: 0.8}

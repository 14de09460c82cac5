base: link3.yaml
components:
  c2: {kind: constant, value: 0.3}

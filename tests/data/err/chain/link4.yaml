base: link5.yaml
components:
  c4: {kind: constant, value: 0.5}

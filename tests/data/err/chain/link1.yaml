base: link2.yaml
components:
  c1: {kind: constant, value: 0.2}

base: ../chain/a.yaml
components:
  b: {kind: constant, value: 0.5}

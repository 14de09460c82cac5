base: chain/a.yaml
components:
  top: {kind: constant, value: 0.5}

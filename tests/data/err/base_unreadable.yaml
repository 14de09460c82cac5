base: chain/missing.yaml
parameters: /dev/zero
components:
  top: {kind: constant, value: 0.5}

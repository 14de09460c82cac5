# Ten patches deep in `base`: a chain, not a circle.
base: chain/link0.yaml
components:
  top: {kind: constant, value: 0.5}

components:
  top: {kind: constant, value: 0.5}
mods: [chain, chain/none.yaml]

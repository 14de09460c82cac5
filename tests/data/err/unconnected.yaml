components:
  ref: {kind: constant, value: 1}
  sum1: {kind: summer}
  sw1: {kind: switch, positive: ref}
  mul1: {kind: multiplier, inputs: [ref]}

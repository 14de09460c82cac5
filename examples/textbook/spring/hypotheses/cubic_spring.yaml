mod: cubic_spring
title: "A hardening spring: a cubic term in the stiffness"
physics: "the spring's force is k·x + k3·x³ rather than k·x, so large swings ring faster and the static deflection is less than F/k"
inputs:
  k3: {default: 0, range: [0, 300], neutral: 0, symbol: k₃, unit: N/m³, description: "the cubic stiffness"}
add:
  cs_x2: {kind: multiplier, inputs: [X, X]}
  cs_x3: {kind: multiplier, inputs: [cs_x2, nX], description: "−X³"}
  cs_k3: {kind: pot, input: cs_x3, expression: (k3/m)*0.0625/10, description: "k3·x³/m on the machine's scales"}
connect:
  V: [cs_k3*10]

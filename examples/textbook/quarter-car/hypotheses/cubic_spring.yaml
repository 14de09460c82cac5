mod: cubic_spring
title: "A progressive suspension spring: a cubic term in its stiffness"
physics: "the spring's force is k_s·d + k3·d³ rather than k_s·d, so large travels meet a stiffer spring: the body is kicked harder and the travel peaks less"
inputs:
  k3: {default: 0, range: [0, 2.0e7], neutral: 0, symbol: k₃, unit: N/m³, description: "the cubic stiffness"}
add:
  cs_nt2: {kind: multiplier, inputs: [NT, NT]}
  cs_nt3: {kind: multiplier, inputs: [cs_nt2, NT], description: "NT³ = −d³/0.1³"}
  cs_k3:  {kind: pot, input: cs_nt3, expression: k3*0.001/4500/10, description: "k3·Dfs³/Ffs on a gain-10 input"}
connect:
  FS: [cs_k3*10]

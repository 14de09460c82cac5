mod: t4_radiation
title: "Radiation: eps·sigma·A·(T_K^4 − Ta_K^4)"
physics: "the block radiates to the room as a grey body (outside the catalogue: a loss in T⁴ of kelvins)"
inputs:
  epsA: {default: 0.08, range: [0, 0.5], neutral: 0, unit: m², description: "emissivity × area"}
add:
  r_y:   {kind: summer, inputs: [X*0.25, one*0.682875], description: "−T_K/400 K"}
  r_y2:  {kind: multiplier, inputs: [r_y, r_y]}
  r_y4:  {kind: multiplier, inputs: [r_y2, r_y2], description: "(T_K/400)^4"}
  r_ya4: {kind: constant, value: ((Ta+273.15)/400)^4}
  r_pot: {kind: pot, input: r_y4, expression: epsA*5.67e-8*400^4/(100*C)*10}
  r_pa:  {kind: pot, input: r_ya4, expression: epsA*5.67e-8*400^4/(100*C)*10}
connect:
  X: [r_pot, r_pa*-1]

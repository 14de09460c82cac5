mod: sat_inductor
title: "Saturating inductor: L falls with the current, L = L0/(1 + a·i²)"
physics: "the inductor's core saturates at large current, so its inductance falls and the current rises faster and rings higher on large steps than on small ones"
inputs:
  sat_a: {default: 0, range: [0, 2.5], neutral: 0, symbol: a, unit: 1/A², description: "1/i_sat²: L = L0/(1 + a·i²)"}
add:
  sat_e: {kind: summer, inputs: [pu*-10, pr*10, pc*10], description: "e = U − (R/L)I − VC, the net voltage over L (machine)"}
  sat_i2: {kind: multiplier, inputs: [I, I]}
  sat_ei2: {kind: multiplier, inputs: [sat_i2, sat_e]}
  sat_k: {kind: pot, input: sat_ei2, expression: 4*sat_a/10, description: "a·i² on I's 2 A scale"}
connect:
  I: [sat_k*-10]

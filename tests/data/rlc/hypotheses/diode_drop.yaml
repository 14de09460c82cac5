mod: diode_drop
title: "A diode-like forward drop in the loop"
physics: "a junction in the loop takes a roughly constant voltage V_f opposing the current, so the ringing decays linearly and stops early"
inputs:
  v_f: {default: 0, range: [0, 2], neutral: 0, symbol: V_f, unit: V, description: "forward drop"}
add:
  dd_sgn: {kind: function, function: tanh, gain: 50, input: I, description: "sign(i), smoothed over 2 % of I's scale"}
  dd_p: {kind: pot, input: dd_sgn, expression: v_f/(2*1000*L)/10, description: "V_f/L on I's 2 A scale"}
connect:
  I: [dd_p*10]

mod: heater_mass
title: "Heater element with a thermal mass of its own: a share of the power through a 20 s lag"
physics: "the heating element has its own heat capacity and a finite conductance to the block, so the heat it delivers rises and falls with a lag of C_h/G_h after each switching"
description: |
  A lag time has no exact neutral value, so (as the steering gear's second-order spool does)
  the free parameter is the share of the heater power that goes through the element's lag
  tau_h = 20 s: 0 is the patch exactly, 1 the whole power through the element.
parameters:
  hm_tau: {value: 20, unit: s, description: "the element's time constant C_h/G_h"}
inputs:
  hm_share: {default: 0, range: [0, 1], neutral: 0, symbol: share, unit: "1", description: "share of the heater power through the element"}
add:
  hm_in:  {kind: pot, input: heat, expression: 1/(hm_tau*0.1*10)}
  hm_fb:  {kind: pot, input: hm_q, expression: 1/(hm_tau*0.1*10)}
  hm_q:   {kind: integrator, inputs: [hm_in*10, hm_fb*10], description: "−q: the element's delivered share, lagged"}
  hm_p:   {kind: pot, input: hm_q, expression: P/(100*C)*10*hm_share}
set:
  ph: {scale: 1 - hm_share}
connect:
  X: [hm_p]

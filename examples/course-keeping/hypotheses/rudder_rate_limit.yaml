mod: rudder_rate_limit
title: "Rudder rate limit: the actuator slews slower than the paper's 20 °/s"
physics: "the steering gear cannot move the rudder as fast as the controller asks, so large orders are followed late"
description: |
  The rudder rate is clipped to ±ω_lim before the rudder integrator, below the paper's ω_max of
  20 °/s (a weaker pump, a throttled valve). At ω_lim = 20 °/s the clip meets the actuator's own
  limit and changes nothing. For the ideal actuator (ideal.yaml), whose rate is `rate_cmd`.
inputs:
  rl_omega: {default: 20, range: [2, 20], neutral: 20, symbol: ω_lim, unit: deg/s, description: rudder rate limit}
add:
  rl_ref: {kind: constant, value: 1, description: reference}
  pot_rl: {kind: pot, input: rl_ref, expression: rl_omega/d_fs, description: ω_lim/35}
  rl_hi:  {kind: min, inputs: [rate_cmd, pot_rl], description: "the rate order, at most +ω_lim"}
  rl_lo:  {kind: max, inputs: [rl_hi, pot_rl*-1], description: "…and at least −ω_lim"}
set:
  gate: {positive: rl_lo}

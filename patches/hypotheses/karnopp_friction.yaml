mod: karnopp_friction
title: "Karnopp stick: inside eq. 9's stick band the rate is driven to zero, θ̈ = −k·θ̇"
physics: "a stuck rudder stops, where eq. 9 lets it creep at just under ε for as long as it stays stuck"
description: |
  Eq. 9 freezes θ̇ on entering its stick band (|θ̇| ≤ ε, |T_d| ≤ T_s), so a stuck rudder creeps
  at up to ε. Karnopp's model (1985) and modern simulators hold the stuck rate at zero. While
  stuck, θ̇ is fed back across integrator 25 at the rate k (1/s); k = 0 is eq. 9 as written,
  k = 100/s (patches/mods/karnopp-friction.yaml) stops the rudder within 0.1 s of sticking.
source: "D. Karnopp, J. Dyn. Sys. Meas. Control 107 (1985) 100–103; the range's top, 100/s, keeps k·dt = 0.05 at dt = 0.5 ms"
inputs:
  kf_rate: {default: 0, range: [0, 100], neutral: 0, symbol: k, unit: "1/s", description: "rate at which a stuck rudder's θ̇ is driven to zero"}
add:
  kf_zero:  {kind: constant, value: 0.0}
  kf_held:  {kind: switch, control: cmp_stick, positive: kf_zero, negative: inv25}
  kf_stuck: {kind: switch, control: cmp_move, positive: kf_zero, negative: kf_held, description: "−θ̇n while stuck, else 0"}
  pot_kf:   {kind: pot, input: kf_stuck, expression: kf_rate/100}
connect:
  sum_acc: [pot_kf*10]

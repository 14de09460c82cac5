mod: karnopp-friction
title: Karnopp stick–slip friction — inside eq. 9's stick band the rudder's rate is held at zero
description: |
  Equation 9 already has Karnopp's stick band (1985): while |θ̇| ≤ ε and |T_d| ≤ T_s the
  friction balances the driving torque, so θ̈ = 0. But θ̇ is not reset: it stays at the value
  it had on entering the band (just under ε), and the "stuck" rudder creeps at up to
  0.01 °/s for as long as it stays stuck, so it never settles (docs/figures.md, the 60 s run).
  Karnopp's model treats a rate inside the band as zero; modern simulators hold the stuck
  phase's rate at zero (Modelica's friction elements: "the absolute position remains
  constant"). This mod does that the way an analog programmer would reset integrator 25:
  while the stick branch is selected (cmp_move and cmp_stick both low), θ̇ is fed back
  across integrator 25 through pot_kf, θ̈ = −k·θ̇, so the rate falls to zero within a few
  1/k (at k = 100/s, ε·e^(−k·t) is 2·10⁻⁹ ε after 0.2 s) and the rudder stops within
  ε/k = 10⁻⁴° of where it stuck. On break-away (|T_d| > T_s) or while sliding the feedback is
  switched out and eq. 9 is unchanged. The band is eq. 9's own (ε of pot 24, T_s of eq. 10);
  the mod adds no discontinuity of its own.
source: |
  D. Karnopp, "Computer simulation of stick-slip friction in mechanical dynamic systems",
  J. Dyn. Sys., Meas., Control 107 (1985) 100–103 (the band of small rates treated as zero
  rate, friction balancing the applied force); Modelica Standard Library,
  Mechanics.Translational/Rotational PartialFriction (stuck phase: rate zero). k = 100/s is
  this project's choice: fast beside the gear (the slowest stick lasts seconds) and slow
  beside the step (k·dt = 0.05 at dt = 0.5 ms).
inputs:
  kf_rate: {default: 100, unit: 1/s, description: "k: the rate at which θ̇ is driven to zero while stuck (0: eq. 9 as written)"}
add:
  kf_zero:  {kind: constant, value: 0.0, description: "ground, for the switches' other throw"}
  kf_held:  {kind: switch, control: cmp_stick, positive: kf_zero, negative: inv25, description: "−θ̇n unless breaking away"}
  kf_stuck: {kind: switch, control: cmp_move, positive: kf_zero, negative: kf_held, description: "−θ̇n while stuck (|θ̇| ≤ ε, |T_d| ≤ T_s), else 0"}
  pot_kf:   {kind: pot, input: kf_stuck, expression: kf_rate/100, description: "k/100: into sum_acc at gain 10, integrator 25 at gain 10"}
connect:
  sum_acc: [pot_kf*10]   # θ̈ = −k·θ̇ while stuck (not a torque: T_d and the friction logic are untouched)

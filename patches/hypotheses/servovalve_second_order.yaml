mod: servovalve_second_order
title: "Second-order spool: a share of the spool velocity through a critically damped stage at ω = 100 rad/s"
physics: "the main spool's mass and the oil in its end chambers make it lag the pilot stage, as in Merritt's two-stage valve"
description: |
  Eq. 2 moves the spool at once with the pilot flow (ż = K4·x). In Merritt's two-stage
  force-feedback valve the spool velocity lags the pilot through a second-order stage; here two
  equal lags 1/ω, ζ = 1, ω = 100 rad/s (patches/mods/servovalve-second-order.yaml, the sources
  there). A lag time has no exact neutral value (eq. 2 is the limit 1/ω → 0), so the free
  parameter is the share of ż that goes through the stage: 0 is eq. 2 exactly, 1 is the
  second-order spool.
source: "H. E. Merritt, Hydraulic Control Systems (1967), ch. 7; ω = 100 rad/s, ζ = 1: Hopsan's servovalve defaults"
parameters:
  sv_omega: {value: 100, unit: rad/s, description: "ω of the spool stage"}
inputs:
  sv_share: {default: 0, range: [0, 1], neutral: 0, symbol: share, unit: "1", description: "share of the spool velocity through the second-order stage"}
add:
  sv_w1:  {kind: pot, input: amp_x, expression: sv_omega/100}
  sv_w2:  {kind: pot, input: sv_l1, expression: sv_omega/100}
  sv_l1:  {kind: integrator, inputs: [sv_w1*100, sv_w2*100], description: "−x₁"}
  sv_w3:  {kind: pot, input: sv_l1, expression: sv_omega/100}
  sv_w4:  {kind: pot, input: sv_l2, expression: sv_omega/100}
  sv_l2:  {kind: integrator, inputs: [sv_w3*100, sv_w4*100], description: "x₂"}
  sv_p:   {kind: pot, input: sv_l2, expression: K4*x_max/(10*z_max*beta)*sv_share}
set:
  pot4: {scale: 1 - sv_share}
connect:
  int_z: [sv_p*10]

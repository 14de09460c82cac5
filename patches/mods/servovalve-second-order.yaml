mod: servovalve-second-order
title: Two-stage servovalve with a second-order spool stage (Merritt's force-feedback valve; ω = 100 rad/s, ζ = 1)
description: |
  Chapter IV's second recommendation: "a higher order servovalve". Eq. 2 makes the main spool's
  velocity follow the pilot stage at once (ż = K4·x, the spool an integrator inside the wand
  spring's force feedback K3, so the closed spool loop is first order with 1/τ = K3·K4/K2 =
  17 rad/s). In Merritt's two-stage force-feedback valve the pilot flow moves the spool against
  the oil trapped in its end chambers and the spool's own mass, so the spool velocity lags the
  pilot's command as a second-order stage. Here it follows K4·x through two equal lags 1/ω (a
  critically damped stage, ζ = 1): ẋ₁ = ω·(x/x_max − x₁), ẋ₂ = ω·(x₁ − x₂), ż = K4·x_max·x₂,
  with x still limited at ±x_max and the spool still on its stops at ±z_max. The force feedback
  through pot 5 and the dead band are unchanged. `sv_share` takes a share of ż through the
  stage (1 here; 0 is eq. 2 exactly), which is how the catalogue hypothesis weighs it.
source: |
  Wessman 1972, chapter II (the baseline's valve "a vast degree of simplification of Merritt's
  expression"; the NSRDC found the design values "difficult to obtain") and chapter IV ("a higher
  order servovalve"); H. E. Merritt, Hydraulic Control Systems (Wiley, 1967), ch. 7, the two-stage
  force-feedback valve. The thesis and Merritt give no constants for this valve; ω = 100 rad/s
  and ζ = 1 are the default spool dynamics of the servovalve components of Hopsan (Linköping
  University's fluid-power simulator; Hydraulic43Valve: omega_h = 100, delta_h = 1.0).
parameters:
  sv_omega: {value: 100, unit: rad/s, description: "ω of the spool stage (two equal lags 1/ω, ζ = 1)"}
inputs:
  sv_share: {default: 1.0, unit: "1", description: "share of the spool velocity through the second-order stage (0: eq. 2)"}
add:
  sv_w1:  {kind: pot, input: amp_x, expression: sv_omega/100, description: "ω/100·xn"}
  sv_w2:  {kind: pot, input: sv_l1, expression: sv_omega/100}
  sv_l1:  {kind: integrator, inputs: [sv_w1*100, sv_w2*100], description: "−x₁ (gain 100: a ×10 integrator)"}
  sv_w3:  {kind: pot, input: sv_l1, expression: sv_omega/100}
  sv_w4:  {kind: pot, input: sv_l2, expression: sv_omega/100}
  sv_l2:  {kind: integrator, inputs: [sv_w3*100, sv_w4*100], description: "x₂: xn after two lags 1/ω"}
  sv_p:   {kind: pot, input: sv_l2, expression: K4*x_max/(10*z_max*beta)*sv_share, description: "the spool drive through the stage"}
set:
  pot4: {setting: ~, expression: K4*x_max/(10*z_max*beta)*(1 - sv_share)}
connect:
  int_z: [sv_p*10]

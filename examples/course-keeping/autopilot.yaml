mod: autopilot
title: S-surface course-keeping autopilot with its conditional decision mechanism, and a Nomoto yaw model
description: |
  The controller of the second source (Applied Sciences 9(16):3285, eq. 12 and Algorithm 1),
  patched as a 1970s machine could have had it. It adds to a patch that provides the rudder
  angle `delta` (δ/35°) and takes the held order `delta_cmd` into its actuator.

  Yaw: a first-order Nomoto model, T·ṙ + r = K·(δ + d), ψ̇ = r, with d a yaw disturbance given as
  the rudder angle that would cancel it. The paper gives no full-scale coefficients, so typical
  non-dimensional values are taken: K′ = K·L/U = 0.65 and T′ = T·U/L = 2.0, within the range
  Fossen gives for ships (Handbook of Marine Craft Hydrodynamics and Motion Control, 2011,
  §7.2). They are scaled to a 76 m submarine at 15 kn (U = 7.72 m/s): K = 0.066 s⁻¹ and
  T = 19.7 s. With 35° of rudder it turns at 2.3 °/s, a tactical diameter of about 2.5 lengths,
  consistent with a gear of ±35° that slews at a few degrees per second.

  Controller: e = ψ − ψ_d and ė = r; o = 2/(1 + exp(−k_e·e − k_v·ė)) − 1 with e in degrees and ė in
  °/s; the order is δ_order = −δ_max·o (positive rudder turns the boat to positive ψ).
  Decision: a relay with hysteresis starts the gear when |δ_order − δ| > 1° and stops it within
  0.05°. A track-hold gives the gear the live order while it runs and holds the last one when
  it stops.
  Machine units: ψ/10°, r/(3 °/s), δ/35°.
source: Applied Sciences 9(16):3285 (2019), eq. 12 and Algorithm 1; Fossen (2011) §7.2 for K′, T′
parameters:
  L_sub:   {value: 76,   unit: m,   description: length of the submarine}
  U_sub:   {value: 7.72, unit: m/s, description: "speed, 15 kn"}
  K_prime: {value: 0.65, unit: "1", description: Nomoto gain, non-dimensional}
  T_prime: {value: 2.0,  unit: "1", description: Nomoto time constant, non-dimensional}
  K_yaw:   {value: K_prime*U_sub/L_sub, unit: 1/s, description: "Nomoto K: r = K·δ in steady turn"}
  T_yaw:   {value: T_prime*L_sub/U_sub, unit: s, description: Nomoto T}
  psi_fs:  {value: 10, unit: deg, description: full scale of ψ}
  r_fs:    {value: 3,  unit: deg/s, description: full scale of r}
  d_fs:    {value: 35, unit: deg, description: "full scale of δ, δ_order and d"}
inputs:
  k_e:         {default: 1.0, description: "S-surface error gain, per degree"}
  k_v:         {default: 0.5, description: "S-surface rate gain, per °/s"}
  psi_d:       {default: {steps: [[0, 0]]}, unit: deg, description: desired heading}
  disturbance: {default: {steps: [[0, 2.0], [60, -3.0]]}, unit: deg, description: "yaw moment as the rudder angle that cancels it: 2° from t = 0, −3° from 60 s"}
add:
  # ---- yaw model: T·ṙ + r = K·(δ + d), ψ̇ = r ----------------------------------------------
  dist:      {kind: command, input: disturbance, full_scale: 35}
  pot_kd:    {kind: pot, input: delta, expression: K_yaw*d_fs/(r_fs*T_yaw), description: "K/T on δ"}
  pot_kdist: {kind: pot, input: dist,  expression: K_yaw*d_fs/(r_fs*T_yaw), description: "K/T on d"}
  pot_t:     {kind: pot, input: int_r, expression: 1/T_yaw, description: 1/T}
  int_r:     {kind: integrator, inputs: [pot_kd, pot_kdist, pot_t], description: −r/r_fs}
  pot_psi:   {kind: pot, input: int_r, expression: r_fs/psi_fs}
  int_psi:   {kind: integrator, inputs: [pot_psi], description: ψ/psi_fs}
  # ---- S-surface controller -------------------------------------------------------------
  psi_cmd:   {kind: command, input: psi_d, full_scale: 10}
  yaw_err:   {kind: summer, inputs: [psi_cmd, int_psi*-1], description: e = ψ − ψ_d}
  ctl:       {kind: s_surface, error: yaw_err, rate: int_r*-1, k_e: k_e, k_v: k_v, error_scale: psi_fs, rate_scale: r_fs}
  delta_order: {kind: inverter, input: ctl, description: δ_order/δ_max = −o}
  # ---- conditional decision mechanism ---------------------------------------------------
  dev:       {kind: summer, inputs: [delta_order, delta*-1], description: −(δ_order − δ)}
  abs_dev:   {kind: function, function: abs, input: dev}
  gear_on:   {kind: relay, input: abs_dev, on: 1/d_fs, off: 0.05/d_fs, description: "+1 while the gear runs"}
  delta_cmd: {kind: track_hold, input: delta_order, control: gear_on, description: "the order the gear follows"}
pens:
  - {id: psi,         label: ψ,        signal: int_psi,     full_scale: 10, unit: deg}
  - {id: delta,       label: δ,        signal: delta,       full_scale: 35, unit: deg}
  - {id: delta_order, label: δ_order,  signal: delta_order, full_scale: 35, unit: deg}
  - {id: gear_on,     label: gear on,  signal: gear_on,     full_scale: 1,  unit: "1"}

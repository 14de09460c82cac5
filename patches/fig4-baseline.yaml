patch: fig4-baseline
title: Figure 4 — NSRDC steering-gear simulation (pots 10, 11 and eq. 7 corrected)
description: |
  The submarine electro-hydraulic steering gear as the NSRDC ran it in 1971 and the 1972
  thesis duplicated it on a COMCOR CI-5000, with the thesis's corrections of what was first
  communicated (pots 10 and 11 with K6 + A²/K12, gain 10 on integrator 9, the sign of eq. 7).
  The drawing of Figure 4 is lost: the wiring is reconstructed from equations 1–13 and the
  pot expressions of Table II, in machine units (±1 = full scale), with inverting summers and
  integrators and input gains of 1 and 10. Pots keep their thesis numbers (pot1 … pot32);
  integrator 9 integrates Ṗ_L and integrator 25 integrates θ̈, as in the text. Every other
  amplifier is named by what it computes.

  Machine units: θn = θ/35°, θ̇n = θ̇/(10 °/s), P = P_L/3000 psi, zn = z/0.5 in, xn = x/0.002 in,
  yn = y/17 in, torques in units of T_Fmax = 1.1661·10⁶ in-lbf (T_H in units of T_Hmax). θ̇max =
  10 °/s is the scaling full scale of the rate, not a design rate: the gear slews at about 4.5 °/s.
source: E. E. Wessman, NPS thesis 1972, Figure 4 and Table II; ../shared/reference/steering-gear.md
parameters: table1.yaml
time_scale: 1
inputs:
  theta0: {default: {steps: [[0.0, 35.0]]}, unit: deg, description: "rudder order θ0 (helm): a 35° step at t = 0"}
  speed_ratio: {default: 1.0, range: [0, 1], description: "ship speed V/V0; T_H goes with its square (pot_v)"}

components:
  # ---- references ----------------------------------------------------------------------
  ref:     {kind: constant, value: 1.0, description: "+1 reference"}
  ref_neg: {kind: constant, value: -1.0, description: "−1 reference"}
  # ---- eq. 1: the flapper, x = sat[K1·θmax·(θ0/θmax − y/y_max) − K3·z]/K2 -------------------
  cmd:     {kind: command, input: theta0, full_scale: 35, description: "θ0/θmax"}
  inv_cmd: {kind: inverter, input: cmd}
  pot1:    {kind: pot, input: inv_cmd, setting: 0.9546, expression: K1*theta_max/(100*K2*x_max)}
  pot2:    {kind: pot, input: sum_y,   setting: 0.9546, expression: K1*theta_max/(100*K2*x_max)}
  pot5:    {kind: pot, input: inv_z,   setting: 0.1136, expression: K3*z_max/(100*K2*x_max)}
  amp_x:
    kind: summer
    inputs: [pot1*10, pot2*10, pot5*10]
    feedback: pot3          # pot 3 in the feedback path: gain 100 from gain-10 inputs
    limits: [-1, 1]         # feedback limiter: x = ±x_max
    description: xn = 100·(pot1·θ0n − pot2·yn − pot5·zn), limited to ±1
  pot3:    {kind: pot, input: amp_x, setting: 0.1, expression: "0.1", note: "“simulation technique”: feedback pot of the flapper amplifier (reading)"}

  # ---- eq. 2: the spool, ż = K4·x, a bounded integrator ------------------------------------
  pot4:    {kind: pot, input: amp_x, setting: 0.1500, expression: K4*x_max/(10*z_max*beta)}
  int_z:   {kind: integrator, inputs: [pot4*10], limits: [-1, 1], description: "−zn (spool on its stops at ±z_max)"}
  inv_z:   {kind: inverter, input: int_z, description: "zn"}
  # ---- eqs. 3–4: dead band and multiple flow gain ----------------------------------------
  pot6:    {kind: pot, input: ref, setting: 0.05, expression: db}
  pot7:    {kind: pot, input: ref, setting: 0.05, expression: db}
  dz:      {kind: dead_zone, input: int_z, upper: pot6, lower: pot7, description: "−z′"}
  xabs_z:  {kind: function, function: x_abs_x, input: dz, description: "−z′·|z′|"}
  pot8:    {kind: pot, input: dz, setting: 0.5, expression: "0.5"}
  pot9:    {kind: pot, input: xabs_z, setting: 0.5, expression: "0.5"}
  sum_z2:  {kind: summer, inputs: [pot8, pot9], description: "z″ = 0.5·z′ + 0.5·z′·|z′|"}
  # ---- eq. 5: valve flow, Q/Q_max = z″·sgn(Δ)·√|Δ|, Δ = Ps/p_max − sgn(z″)·P_L/p_max -------
  cmp_z:   {kind: comparator, input: sum_z2, description: "sgn z″"}
  inv9:    {kind: inverter, input: int9, description: "−P"}
  sw_p:    {kind: switch, control: cmp_z, positive: inv9, negative: int9, description: "−sgn(z″)·P"}
  pot12:   {kind: pot, input: ref,  setting: 0.5, expression: Ps/p_max}
  pot13:   {kind: pot, input: sw_p, setting: 0.5, expression: P_Lmax/p_max}
  sum_d:   {kind: summer, inputs: [pot12, pot13], description: "−Δ/p_max"}
  sq_d:    {kind: function, function: signed_sqrt, input: sum_d, description: "−sgn(Δ)·√|Δ/p_max|"}
  mul_q:   {kind: multiplier, inputs: [sum_z2, sq_d], description: "−Q/Q_max"}
  # ---- eq. 7a: continuity, Ṗ_L = [Q − A·L·cosθ·θ̇·π/180]/(K6 + A²/K12) — integrator 9 ------
  pot10:   {kind: pot, input: mul_q, setting: 0.406, expression: Q_max/(10*P_Lmax*(K6 + A^2/K12))}
  pot11:   {kind: pot, input: mul_c, setting: 0.6060, expression: A*L*theta_dot_max*(pi/180)/(10*P_Lmax*(K6 + A^2/K12))}
  int9:    {kind: integrator, inputs: [pot10*10, pot11*10], description: "P = P_L/P_Lmax"}
  mul_c:   {kind: multiplier, inputs: [cos_th, int25], description: "cosθ·θ̇n"}
  # ---- θ̇ and θ: integrator 25 integrates θ̈ ----------------------------------------------
  int25:     {kind: integrator, inputs: [sum_acc*10], description: "θ̇n"}
  inv25:     {kind: inverter, input: int25, description: "−θ̇n (taken by the damping modifications)"}
  pot27:     {kind: pot, input: int25, setting: 0.2857, expression: theta_dot_max/theta_max}
  int_theta: {kind: integrator, inputs: [pot27], description: "−θn"}
  inv_theta: {kind: inverter, input: int_theta, description: "θn"}
  # ---- the sin–cos generator (input range ±200°) -----------------------------------------
  pot28:   {kind: pot, input: int_theta, setting: 0.1750, expression: theta_max/200}
  sin_th:  {kind: sin, input: pot28, full_scale_deg: 200, description: "−sinθ"}
  cos_th:  {kind: cos, input: pot28, full_scale_deg: 200, description: "cosθ"}
  # ---- eq. 6: ram position, y = L·sinθ + A·P_L/K12 ----------------------------------------
  pot14:   {kind: pot, input: inv9,   setting: 0.0177, expression: A*P_Lmax/(K12*y_max)}
  pot15:   {kind: pot, input: sin_th, setting: 0.8824, expression: L/(2*y_max)}
  sum_y:   {kind: summer, inputs: [pot15, pot15, pot14], description: "yn (pot 15 into two gain-1 inputs: L/y_max)"}

  # ---- eq. 13: pressure torque, T_P = L·A·P_L·cosθ ----------------------------------------
  mul_pc:  {kind: multiplier, inputs: [int9, cos_th], description: "P·cosθ"}
  pot32:   {kind: pot, input: mul_pc, setting: 0.6175, expression: T_Pmax/(10*T_Fmax)}

  # ---- eqs. 11–12: hydrodynamic torque, T_H = T_Hmax·(V/V0)²·[K7·θn − K8·θn·|θn|] ---------
  pot30:   {kind: pot, input: int_theta, setting: 0.15, expression: K7/10}
  xabs_th: {kind: function, function: x_abs_x, input: inv_theta, description: "θn·|θn|"}
  pot29:   {kind: pot, input: xabs_th, setting: 0.25, expression: K8/10}
  sum_h:   {kind: summer, inputs: [pot30*10, pot29*10], description: "K7·θn − K8·θn·|θn|"}
  pot_v:   {kind: pot, input: sum_h, expression: speed_ratio^2, description: "T_H/T_Hmax"}
  pot31:   {kind: pot, input: pot_v, setting: 0.3370, expression: T_Hmax/(10*T_Fmax)}

  # ---- the driving torque T_d = T_P + T_H (in T_Fmax) ----------------------------------------
  sum_td:  {kind: summer, inputs: [pot32*10, pot31*10], description: "−T_d/T_Fmax (the torques a modification adds come in here)"}
  inv_td:  {kind: inverter, input: sum_td, description: "T_d/T_Fmax"}
  # ---- eq. 10: static friction, T_s = C_D·R·√[(W + K9|θ|)² + (K11|θ| + A|P_L|)²] + K10 -----
  abs_th:  {kind: function, function: abs, input: int_theta, description: "|θn|"}
  abs_p:   {kind: function, function: abs, input: int9, description: "|P|"}
  pot19:   {kind: pot, input: ref,    setting: 0.0233, expression: W/S_a}
  pot18:   {kind: pot, input: abs_th, setting: 0.9768, expression: K9*theta_max/S_a}
  sum_a:   {kind: summer, inputs: [pot19, pot18], description: "−(W + K9|θ|)/1.075·10⁶"}
  sq_a:    {kind: function, function: square, input: sum_a}
  pot17:   {kind: pot, input: abs_th, setting: 0.3044, expression: K11*theta_max/S_b}
  pot16:   {kind: pot, input: abs_p,  setting: 0.6957, expression: A*P_Lmax/S_b}
  sum_b:   {kind: summer, inputs: [pot17, pot16], description: "−(K11|θ| + A|P_L|)/3.45·10⁵"}
  sq_b:    {kind: function, function: square, input: sum_b}
  pot21:   {kind: pot, input: sq_a, setting: 0.9066, expression: (S_a/S_r)^2}
  pot20:   {kind: pot, input: sq_b, setting: 0.0934, expression: (S_b/S_r)^2}
  sum_r:   {kind: summer, inputs: [pot21, pot20], description: "−(bearing load/1.129·10⁶)²"}
  sqrt_r:  {kind: function, function: sqrt_abs, input: sum_r, description: "bearing load/1.129·10⁶"}
  pot22:   {kind: pot, input: ref,    setting: 0.1286, expression: K10/T_Fmax}
  pot23:   {kind: pot, input: sqrt_r, setting: 0.8714, expression: C_D*R*S_r/T_Fmax}
  sum_ts:  {kind: summer, inputs: [pot22, pot23], description: "−T_s/T_Fmax"}
  inv_ts:  {kind: inverter, input: sum_ts, description: "T_s/T_Fmax"}
  # ---- eq. 9: friction logic with comparators and electronic switches ----------------------
  abs_w:      {kind: function, function: abs, input: int25, description: "|θ̇n|"}
  pot24:      {kind: pot, input: ref_neg, setting: 0.0010, expression: eps_rate/theta_dot_max, note: "ε = 0.01 °/s, as Table II prints (.0010)"}
  cmp_move:   {kind: comparator, inputs: [abs_w, pot24], description: "+1 while |θ̇| > ε (sliding)"}
  cmp_w:      {kind: comparator, input: int25, description: "sgn θ̇"}
  sw_slide:   {kind: switch, control: cmp_w, positive: sum_ts, negative: inv_ts, description: "−T_s·sgnθ̇"}
  sw_h:       {kind: switch, control: cmp_move, positive: sw_slide, description: "sliding: −T_s·sgnθ̇; else 0"}
  cmp_td:     {kind: comparator, input: sum_td, description: "−sgn T_d"}
  sw_brk:     {kind: switch, control: cmp_td, positive: sum_ts, negative: inv_ts, description: "T_s·sgn T_d"}
  brk:        {kind: summer, inputs: [sum_td, sw_brk], description: "break-away: T_d − T_s·sgn T_d"}
  abs_td:     {kind: function, function: abs, input: sum_td, description: "|T_d|"}
  cmp_stick:  {kind: comparator, inputs: [abs_td, sum_ts], description: "+1 when |T_d| > T_s"}
  sw_stuck:   {kind: switch, control: cmp_stick, positive: brk, description: "break-away, or 0 (stuck: T_F = −T_d)"}
  sw_g:       {kind: switch, control: cmp_move, positive: inv_td, negative: sw_stuck, description: "T_d (sliding), break-away or 0"}

  # ---- eq. 8: θ̈ = (T_P + T_H + T_F)/I, with T_c = (pot26/pot25)·T_s while sliding -----------
  pot25:   {kind: pot, input: sw_g, setting: 0.1282, expression: T_Fmax/(100*I*theta_dot_max)}
  pot26:   {kind: pot, input: sw_h, setting: 0.1269, expression: k_c*T_Fmax/(100*I*theta_dot_max)}
  sum_acc: {kind: summer, inputs: [pot25*10, pot26*10], description: "−θ̈/(10·θ̇max)"}
pens:
  - {id: theta,     label: θ,   signal: int_theta, full_scale: 35,     unit: deg,    invert: true}
  - {id: theta_dot, label: θ̇,  signal: int25,     full_scale: 10,     unit: deg/s}
  - {id: p_l,       label: P_L, signal: int9,      full_scale: 3000,   unit: psi}
  - {id: z,         label: z,   signal: int_z,     full_scale: 0.5,    unit: in,     invert: true}
  - {id: y,         label: y,   signal: sum_y,     full_scale: 17,     unit: in}
  - {id: t_h,       label: T_H, signal: pot_v,     full_scale: 3.93e6, unit: in-lbf}

run: {t_end: 20, dt: 0.0005, sample: 0.01, method: rk4}

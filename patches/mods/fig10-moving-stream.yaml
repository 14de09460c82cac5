mod: fig10-moving-stream
title: Figure 10 with the moving-stream rudder damping of eqs. 35–42 (pot 33 = 0.1259·V/V0)
description: |
  Kennard & Leibowitz's flat plate with its pivot at quarter chord: a rudder turning at θ̇ in a
  stream V feels ΔM_H·S = −(π/8)·ρ·C³·S·V·θ̇. For the two rudders at V0 = 35 ft/s and 10°/s this
  is 1.144·10⁶ in-lbf, so pot 33 = (ΔM_H·S)max·(V/V0)/(100·I·θ̇max) = 0.1259 at V = V0: the
  theoretical reason for the 0.12 found by trial. It is proportional to V and vanishes at zero
  speed. The pot is computed from these numbers, not typed.
source: Wessman 1972, eqs. 35–42
parameters:
  rho:       {value: 64,     unit: lbm/ft^3, description: sea water density}
  g_c:       {value: 32.174, unit: lbm/slug, description: lbm per slug}
  chord:     {value: 10,     unit: ft,       description: rudder chord C}
  span:      {value: 10,     unit: ft,       description: rudder span S}
  V0:        {value: 35,     unit: ft/s,     description: reference ship speed}
  n_rudders: {value: 2,      unit: "1",      description: rudders on the stock}
  dMHS_max:  {value: "n_rudders*(pi/8)*(rho/g_c)*chord^3*span*V0*(theta_dot_max*pi/180)*12", unit: in-lbf, description: "(ΔM_H·S)max at V0 and θ̇max, both rudders"}
add:
  pot33: {kind: pot, input: inv25, expression: dMHS_max*speed_ratio/(100*I*theta_dot_max), published: 0.1259}
  scale33: {kind: pot, input: pot33, setting: 0.7804, expression: "100*I*theta_dot_max/(10*T_Fmax)", description: "torque units: pot33·100·I·θ̇max is in-lbf, into T_d in units of T_Fmax"}
connect:
  sum_td: [scale33*10]   # into T_d: the friction logic sees the added torque (eq. 9)

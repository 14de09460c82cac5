mod: fig16-still-water-drag
title: Figure 16 — drag of the rudders turning in still water, through an asymmetric square
description: |
  Strip theory on the two rudders turning at θ̇ in still water gives T_R = 88·θ̇·|θ̇| in-lbf
  (θ̇ in deg/s; 8,800 in-lbf at 10°/s). Patched with an asymmetric-square unit (x·|x|) and
  pot 34 = T_R,max/(100·I·θ̇max) = 0.968·10⁻³: negligible beside the friction.
source: Wessman 1972, Figure 16
parameters:
  k_R:    {value: 88, unit: in-lbf/(deg/s)^2, description: still-water drag coefficient of both rudders}
  T_Rmax: {value: k_R*theta_dot_max^2, unit: in-lbf, description: drag at θ̇max}
add:
  sq_w:  {kind: function, function: x_abs_x, input: inv25, description: −θ̇n·|θ̇n|}
  pot34: {kind: pot, input: sq_w, setting: 0.000968, expression: T_Rmax/(100*I*theta_dot_max)}
  scale34: {kind: pot, input: pot34, setting: 0.7804, expression: "100*I*theta_dot_max/(10*T_Fmax)", description: "torque units: pot34·100·I·θ̇max is in-lbf, into T_d in units of T_Fmax"}
connect:
  sum_td: [scale34*10]   # into T_d: the friction logic sees the added torque (eq. 9)

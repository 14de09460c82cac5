mod: fig10-viscous-damping
title: Figure 10 — viscous damping through pot 33 across integrator 25
description: |
  Negative feedback of θ̇ across integrator 25 through a new pot 33: a torque T_D = −c·θ̇ with
  c = 100·I·a33 in-lbf per deg/s. The thesis tried a33 = 0.005 (enough to remove the limit cycle
  of the frictionless load, Figure 11) and a33 = 0.12 (nearly critical damping, Figure 12).
  Choose the level with `--set a33=0.005`.
source: Wessman 1972, Figures 10–12
inputs:
  a33: {default: 0.12, description: "pot 33 setting (0.005 for Figure 11, 0.12 for Figure 12)"}
add:
  pot33: {kind: pot, input: inv25, expression: a33, description: "T_D/(100·I·θ̇max) per θ̇n"}
  scale33: {kind: pot, input: pot33, setting: 0.7804, expression: "100*I*theta_dot_max/(10*T_Fmax)", description: "torque units: pot33·100·I·θ̇max is in-lbf, into T_d in units of T_Fmax"}
connect:
  sum_td: [scale33*10]   # into T_d: the friction logic sees the added torque (eq. 9)

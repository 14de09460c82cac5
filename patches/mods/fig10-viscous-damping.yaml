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
connect:
  sum_acc: [pot33*10]

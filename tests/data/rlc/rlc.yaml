patch: rlc
title: Series RLC driven by u(t) — L di/dt = u − R i − v_C, C dv_C/dt = i
description: |
  L = 10 mH, C = 100 µF, R = 5 Ω: ω0 = 1000 rad/s, ζ = 0.25. Machine units
  I = i/(2 A), VC = v_C/(20 V), U = u/(20 V). time_scale 1000: 1 ms of problem time is 1 s
  on the machine, each rate coefficient (per problem second) divided by 1000 on the machine:
    dI/dτ = (10/(1000 L))·U − (R/(1000 L))·I − (10/(1000 L))·VC = U − 0.5·I − VC
    dVC/dτ = (1/(10·1000·C))·I = I
inputs:
  u: {default: {steps: [[0.001, 10]]}, unit: V, description: source voltage}
  L: {default: 0.01, unit: H, description: inductance}
  C: {default: 0.0001, unit: F, description: capacitance}
  R: {default: 5.0, unit: ohm, description: series resistance}
time_scale: 1000
components:
  U: {kind: command, input: u, full_scale: 20, description: "U = u/(20 V)"}
  pu: {kind: pot, input: U, expression: 10/(1000*L)/10, description: "u/L on I's 2 A scale"}
  pr: {kind: pot, input: I, expression: R/(1000*L)/10, description: "R/L"}
  pc: {kind: pot, input: VC, expression: 10/(1000*L)/10, description: "v_C/L"}
  I: {kind: integrator, inputs: [pu*-10, pr*10, pc*10], description: "I = i/(2 A) = −∫(−U + 0.5 I + VC)"}
  pv: {kind: pot, input: I, expression: 1/(10*1000*C)/10, description: "i/C on VC's 20 V scale"}
  VC: {kind: integrator, inputs: [pv*-10], description: "VC = v_C/(20 V)"}
pens:
  - {id: i, label: i, signal: I, full_scale: 2, unit: A}
  - {id: v_c, label: v_C, signal: VC, full_scale: 20, unit: V}
run: {t_end: 0.03, dt: 0.00001, sample: 0.00005}

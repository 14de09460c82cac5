patch: pendulum
title: Damped large-angle pendulum driven by a torque step
description: |
  θ̈ = −(g/L)·sin θ − c·θ̇ + u/(m·L²), from rest, u a torque step.
  Machine variables: X = θ/Θ (Θ = 120° = 2π/3 rad), V = −θ̇/W (W = 2.5 rad/s),
  U = u/Umax (Umax = 8 N·m), S = sin(θ) from the sine generator, nS = −S.
    dV/dt = −( Umax/(m L² W)·U + c·V + g/(L W)·nS )
    dX/dt = −( W/Θ · V )
time_scale: 1
inputs:
  u: {default: {steps: [[0.5, 5.0]]}, unit: N·m, description: applied torque}
  g: {default: 9.81, unit: m/s^2}
  L: {default: 1.0, unit: m}
  m: {default: 1.0, unit: kg}
  c: {default: 0.5, unit: 1/s, description: viscous damping coefficient (per unit inertia)}
  Theta: {default: 2.0943951, unit: rad, description: full scale of θ (120°)}
  W: {default: 2.5, unit: rad/s, description: full scale of θ̇}
  Umax: {default: 8.0, unit: N·m, description: full scale of u}
components:
  U:   {kind: command, input: u, full_scale: 8}
  pu:  {kind: pot, input: U,  expression: Umax/(m*L^2*W)/10}
  pc:  {kind: pot, input: V,  expression: c/10}
  pg:  {kind: pot, input: nS, expression: g/(L*W)/10}
  V:   {kind: integrator, inputs: [pu*10, pc*10, pg*10]}
  pv:  {kind: pot, input: V,  expression: W/Theta/10, exact: true, description: "θ integrates θ̇: a scale no one can mis-set"}
  X:   {kind: integrator, inputs: [pv*10]}
  S:   {kind: sin, input: X, full_scale_deg: 120}
  nS:  {kind: inverter, input: S}
pens:
  - {id: theta, label: θ, signal: X, full_scale: 120, unit: deg}
  - {id: theta_dot, label: θ̇, signal: V, full_scale: 2.5, unit: rad/s, invert: true}
run: {t_end: 15, dt: 0.001, sample: 0.01, method: rk4}

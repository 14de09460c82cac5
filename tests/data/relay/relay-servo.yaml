patch: relay-servo
title: Relay-feedback position servo — J·θ'' = K·u − b·θ', u = ±U by a relay with hysteresis on r − θ
description: |
  A load of inertia J = 0.5 kg·m² on a motor shaft with viscous friction b = 0.5 N·m·s/rad
  (mechanical time constant J/b = 1 s), motor torque constant K = 0.02 N·m/V. The motor is
  driven by an ideal relay (a comparator with hysteresis) that puts u = +U = +10 V on the
  motor while the error r − θs (θs: the angle through the sensor's 50 ms filter) is above +h and −U while it is below −h (h = 1°). The loop
  settles into a limit cycle about the setpoint: period ≈ 2.3 s, ±3°.
  Physics: θ'' = (K·U/J)·(u/U) − (b/J)·θ' ; K·U/J = 0.4 rad/s² = 22.9 deg/s², b/J = 1 /s.
  Machine units: X = θ/(50°), V = −θ'/(50 °/s) (the integrator's own sign), M = u/(20 V).
    dV/dt = −( K·20/J·(180/π)/50 · M + (b/J)·V )      (0.9167·M + 1.0·V)
    dX/dt = −V
    dS/dt = (X − S)/tau_s
inputs:
  r:   {default: {steps: [[0, 10.0]]}, unit: deg, description: the position setpoint}
  th0: {default: 0.0, unit: deg, range: [-45, 45], description: shaft angle at t = 0}
  J:   {default: 0.5, unit: kg·m², description: inertia of motor and load}
  b:   {default: 0.5, unit: N·m·s/rad, description: viscous friction}
  K:   {default: 0.02, unit: N·m/V, description: motor torque constant}
  U:   {default: 10.0, unit: V, description: relay output amplitude}
  h:   {default: 1.0, unit: deg, description: relay hysteresis half-band}
  tau_s: {default: 0.05, unit: s, description: time constant of the position sensor's filter}
components:
  ref:   {kind: command, input: r, full_scale: 50, description: "r/(50°)"}
  relay: {kind: relay, inputs: [ref, S*-1], on: h/50, off: -h/50, description: "+1 once r − θ > h, −1 once r − θ < −h"}
  pu:    {kind: pot, input: relay, expression: U/20, description: "M = u/(20 V): the relay's ±U"}
  pg:    {kind: pot, input: pu, expression: K*20/J*(180/pi)/50/10, description: "K/J on u, 20 V a unit of M to 50 °/s a unit of V, read at gain 10"}
  pa:    {kind: pot, input: V, expression: b/J/10, description: "b/J on V, read at gain 10"}
  V:     {kind: integrator, inputs: [pg*10, pa*10], description: "V = −θ'/(50 °/s)"}
  X:     {kind: integrator, inputs: [V], ic: -th0/50, description: "X = θ/(50°): −∫V"}
  psx:   {kind: pot, input: X, expression: 1/(tau_s*100), description: "1/tau_s, read at gain 100"}
  pss:   {kind: pot, input: S, expression: 1/(tau_s*100), description: "the same, fed back"}
  S:     {kind: integrator, inputs: [psx*-100, pss*100], ic: -th0/50, description: "S = θs/(50°), the sensor's filtered reading the relay acts on"}
pens:
  - {id: theta, label: θ, signal: X, full_scale: 50, unit: deg}
  - {id: omega, label: θ', signal: V, full_scale: 50, unit: deg/s, invert: true}
  - {id: u, label: u, signal: pu, full_scale: 20, unit: V}
run: {t_end: 20, dt: 0.001, sample: 0.01}

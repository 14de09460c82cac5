patch: thermostat
title: Heated block under an on/off thermostat — C·Ṫ = P·h − G·(T − Ta), sensor lag 2 s
description: |
  A block of heat capacity C = 500 J/K loses heat to ambient Ta = 20 °C through G = 5 W/K and
  is heated by P = 400 W while the thermostat is on (h = 1). A sensor of first-order lag
  tau_s = 2 s reads T; a relay with hysteresis switches the heater on when the reading falls
  below sp − band and off when it rises above sp + band (sp = 60 °C, band = 1 °C).
  Machine units: X = T/(100 °C), S = Ts/(100 °C). time_scale 0.1: the machine runs ten times
  faster than the problem, so every rate coefficient (per problem second) is multiplied by
  1/β = 10 on the machine:
    dX/dτ = 10·[ (P/(100·C))·h − (G/C)·(X − Ta/100) ] = 0.08·h − 0.1·(X − 0.2)
    dS/dτ = 10·(X − S)/tau_s = 5·(X − S)
inputs:
  T0:    {default: 20, unit: degC, range: [0, 100], description: block temperature at t = 0}
  sp:    {default: 60, unit: degC, range: [20, 95], description: thermostat setpoint}
  band:  {default: 1, unit: degC, range: [0.1, 5], description: half-width of the hysteresis band}
  Ta:    {default: 20, unit: degC, description: ambient temperature}
  C:     {default: 500, unit: J/K, description: heat capacity of the block}
  G:     {default: 5, unit: W/K, description: conductance to ambient}
  P:     {default: 400, unit: W, description: heater power}
  tau_s: {default: 2, unit: s, description: sensor lag}
time_scale: 0.1
components:
  one:    {kind: constant, value: 1, description: the reference}
  amb:    {kind: constant, value: Ta/100, description: "Ta/(100 °C)"}
  spc:    {kind: constant, value: sp/100, description: "sp/(100 °C)"}
  relay:  {kind: relay, inputs: [spc, S*-1], on: band/100, off: -band/100, description: "+1 (heat) once sp − Ts > band, −1 once sp − Ts < −band"}
  heat:   {kind: switch, control: relay, positive: one, description: "h: 1 while the relay is on, else 0"}
  ph:     {kind: pot, input: heat, expression: P/(100*C)*10, description: "P/(100 C) per problem s, ×1/β"}
  pg:     {kind: pot, input: X, expression: G/C*10, description: "G/C on X, ×1/β"}
  pa:     {kind: pot, input: amb, expression: G/C*10, description: "G/C on Ta/100, ×1/β"}
  X:      {kind: integrator, inputs: [ph*-1, pg, pa*-1], ic: -T0/100, description: "X = T/100: −∫(−ph + pg − pa)"}
  psx:    {kind: pot, input: X, expression: 1/(tau_s*10*0.1), description: "1/tau_s per problem s, ×1/β, read at gain 10"}
  pss:    {kind: pot, input: S, expression: 1/(tau_s*10*0.1), description: "the same, fed back"}
  S:      {kind: integrator, inputs: [psx*-10, pss*10], ic: -T0/100, description: "S = Ts/100, the sensor reading"}
pens:
  - {id: T, label: T, signal: X, full_scale: 100, unit: degC}
  - {id: Ts, label: T sensor, signal: S, full_scale: 100, unit: degC}
  - {id: heater, label: heater, signal: heat, full_scale: 400, unit: W}
run: {t_end: 600, dt: 0.05, sample: 0.5}

patch: course-keeping-ideal
title: Course keeping (a) — the paper's ideal rate-limited rudder, 20 °/s
description: |
  The actuator of the paper: while the decision mechanism runs it, the rudder moves toward the
  order at ω = (δ_order − δ)/Δt with Δt = 0.01 s, clipped to ±ω_max = 20 °/s. When it stops,
  ω = 0. On the board that is a summer of gain 100 (gain-10 inputs, feedback pot 0.1) with a
  feedback limiter at ω_max, switched by the relay, into a limited integrator (±35°).
source: Applied Sciences 9(16):3285 (2019), Algorithm 1
mods: [autopilot.yaml]
parameters: ../../patches/table1.yaml
inputs:
  omega_max: {default: 20, unit: deg/s, description: rudder rate limit}
components:
  rate_cmd: {kind: summer, inputs: [delta_cmd*10, delta*-10], feedback: fb_rate, limits: [-0.5714, 0.5714], description: "−ω/35, ω = 100·(δ_cmd − δ) within ±20 °/s"}
  fb_rate:  {kind: pot, input: rate_cmd, setting: 0.1}
  gate:     {kind: switch, control: gear_on, positive: rate_cmd, description: "ω while the gear runs, else 0"}
  delta:    {kind: integrator, inputs: [gate], limits: [-1, 1], description: δ/35°}
run: {t_end: 120, dt: 0.001, sample: 0.01}

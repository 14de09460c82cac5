patch: quarter-car
title: Quarter-car suspension — a road step under a 300 kg body on a 40 kg wheel
description: |
  m_s·z̈_s = −F,  m_u·z̈_u = F − k_t·(z_u − r),  F = k_s·d + c_s·ḋ,  d = z_s − z_u (extension +).
  No gravity (displacements about the static equilibrium); the tyre may pull (no lift-off).
  Full scales: r, z_s, z_u, d 0.1 m; v_s 0.5 m/s; v_u 2 m/s; ḋ 2 m/s; F 4500 N (a_s 15 m/s²);
  tyre deflection 0.025 m. Time scale β = 10 (the wheel hop, 74 rad/s, needs it).
  Machine variables: ZS = z_s/0.1, ZU = z_u/0.1, VS = −v_s/0.5, VU = −v_u/2,
  NT = −d/0.1, DV = ḋ/2, FS = F/4500, TD = −(z_u − r)/0.025, R = r/0.1.
    dVS/dτ = −(3·nFS)              [Ffs/(m_s·Ws·β) = 3]
    dVU/dτ = −(5.625·FS + 6.25·TD) [Ffs/(m_u·Wu·β), k_t·Tfs/(m_u·Wu·β)]
    dZS/dτ = −(0.5·VS), dZU/dτ = −(2·VU)
time_scale: 10
inputs:
  road: {default: {ramp: [[0.5, 0], [0.55, 0.05]]}, unit: m, description: road height under the tyre}
  m_s: {default: 300.0, unit: kg, description: sprung (body) mass}
  m_u: {default: 40.0, unit: kg, description: unsprung (wheel) mass}
  k_s: {default: 20000.0, unit: N/m, description: suspension spring}
  c_s: {default: 1500.0, unit: N·s/m, description: suspension damper}
  k_t: {default: 200000.0, unit: N/m, description: tyre spring}
components:
  R:    {kind: command, input: road, full_scale: 0.1, description: "R = r/0.1 m"}
  nR:   {kind: inverter, input: R}
  # body
  pfs:  {kind: pot, input: nFS, expression: 4500/(m_s*0.5*10)/10, description: "Ffs/(m_s·Ws·β)"}
  VS:   {kind: integrator, inputs: [pfs*10], description: "VS = −v_s/0.5"}
  pzs:  {kind: pot, input: VS, expression: 0.5/(0.1*10)/10, description: "Ws/(Zfs·β)", exact: true}
  ZS:   {kind: integrator, inputs: [pzs*10], description: "ZS = z_s/0.1"}
  # wheel
  pfu:  {kind: pot, input: FS, expression: 4500/(m_u*2*10)/10, description: "Ffs/(m_u·Wu·β)"}
  ptd:  {kind: pot, input: TD, expression: k_t*0.025/(m_u*2*10)/10, description: "k_t·Tfs/(m_u·Wu·β)"}
  VU:   {kind: integrator, inputs: [pfu*10, ptd*10], description: "VU = −v_u/2"}
  pzu:  {kind: pot, input: VU, expression: 2/(0.1*10)/10, description: "Wu/(Zfs·β)", exact: true}
  ZU:   {kind: integrator, inputs: [pzu*10], description: "ZU = z_u/0.1"}
  nZU:  {kind: inverter, input: ZU}
  nVU:  {kind: inverter, input: VU, description: "v_u/2"}
  # tyre deflection TD = −(z_u − r)/0.025 = −(4·ZU − 4·R)
  ptz:  {kind: pot, input: ZU, expression: 0.4, exact: true}
  ptr:  {kind: pot, input: nR, expression: 0.4, exact: true}
  TD:   {kind: summer, inputs: [ptz*10, ptr*10], description: "−(z_u − r)/0.025 m"}
  # suspension travel and rate
  NT:   {kind: summer, inputs: [ZS, nZU], description: "−d/0.1 m"}
  DV:   {kind: summer, inputs: [VS*0.25, nVU], description: "ḋ/2 m/s"}
  nDV:  {kind: inverter, input: DV}
  # suspension force FS = (k_s·d + c_s·ḋ)/4500 = −(pks·NT + pcd·nDV)
  pks:  {kind: pot, input: NT, expression: k_s*0.1/4500, description: "k_s·Dfs/Ffs"}
  pcd:  {kind: pot, input: nDV, expression: c_s*2/4500, description: "c_s·Vfs/Ffs"}
  FS:   {kind: summer, inputs: [pks, pcd], description: "F/4500 N"}
  nFS:  {kind: inverter, input: FS, description: "−F/4500 N = a_s/15"}
pens:
  - {id: a_s, label: body accel, signal: nFS, full_scale: 15, unit: m/s^2}
  - {id: z_s, label: body z, signal: ZS, full_scale: 0.1, unit: m}
  - {id: travel, label: travel d, signal: NT, full_scale: 0.1, unit: m, invert: true}
  - {id: z_u, label: wheel z, signal: ZU, full_scale: 0.1, unit: m}
run: {t_end: 4, dt: 0.0005, sample: 0.002, method: rk4}

mod: tyre_damping
title: "Tyre damping: the tyre dissipates as well as springs"
physics: "the tyre's carcass has a viscous loss c_t on the wheel's vertical speed, so the wheel hop dies out faster than the suspension damper alone makes it"
inputs:
  c_t: {default: 0, range: [0, 1000], neutral: 0, symbol: c_t, unit: N·s/m, description: "tyre damping (on the wheel's speed; the road's own rate neglected)"}
add:
  td_pct: {kind: pot, input: VU, expression: c_t/(m_u*10)/10, description: "c_t/(m_u·β) on VU"}
connect:
  VU: [td_pct*10]

patch: course-keeping-gear
title: Course keeping (b) — the Figure 4 steering gear in the loop
description: |
  The autopilot drives the NSRDC steering gear of Figure 4 instead of an ideal rudder: the held
  order δ_cmd replaces the helm's order θ0 at the flapper (`inv_cmd`), and the gear's rudder
  angle θ is δ. Everything else is the baseline gear: valve saturation and dead band, oil
  compressibility, stiction, the hydrodynamic load at V/V0 = 1.
base: ../../patches/fig4-baseline.yaml
mods: [autopilot.yaml]
components:
  inv_cmd: {kind: summer, inputs: [delta_cmd], description: "−δ_cmd, the order at the flapper"}
  delta:   {kind: inverter, input: int_theta, description: δ = θ}
run: {t_end: 120, dt: 0.0005, sample: 0.01}

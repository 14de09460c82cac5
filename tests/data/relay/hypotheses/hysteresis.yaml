mod: hysteresis
title: "Relay hysteresis: the relay switches at a band other than ±h = ±1°"
physics: "the comparator's switching differential is wider or narrower than its nominal ±h, so the shaft overshoots more or less before the drive reverses and the cycle's swing and period change"
inputs:
  hy_scale: {default: 1.0, range: [0.2, 4.0], neutral: 1.0, symbol: s_h, unit: "1", description: "factor on the hysteresis half-band h"}
set:
  relay: {on: h*hy_scale/50, off: -h*hy_scale/50}

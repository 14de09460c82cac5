mod: hysteresis
title: "Hysteresis band: the thermostat switches at a band other than ±1 °C"
physics: "the thermostat's switching differential is wider or narrower than its nominal ±band, so the temperature cycles with a larger or smaller swing and period"
inputs:
  hy_scale: {default: 1.0, range: [0.2, 4.0], neutral: 1.0, symbol: s_b, unit: "1", description: "factor on the hysteresis half-band"}
set:
  relay: {on: band*hy_scale/100, off: -band*hy_scale/100}

mod: sensor_lag
title: "Sensor lag: the thermometer responds slower or faster than tau_s = 2 s"
physics: "the sensor's thermal contact with the block is worse or better than assumed, so its reading, and the thermostat acting on it, lag the block by more or less"
inputs:
  sl_scale: {default: 1.0, range: [0.5, 5.0], neutral: 1.0, symbol: s_τ, unit: "1", description: "factor on the sensor's time constant"}
set:
  psx: {scale: 1/sl_scale}
  pss: {scale: 1/sl_scale}

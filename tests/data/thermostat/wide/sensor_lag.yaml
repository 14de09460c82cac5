mod: sensor_lag
title: "Sensor lag, its range reaching where the patch cannot follow (a pot above 1)"
physics: "the sensor's thermal contact with the block is worse or better than assumed, so its reading, and the thermostat acting on it, lag the block by more or less"
inputs:
  sl_scale: {default: 1.0, range: [0.2, 5.0], neutral: 1.0, symbol: s_τ, unit: "1", description: "factor on the sensor's time constant"}
set:
  psx: {scale: 1/sl_scale}
  pss: {scale: 1/sl_scale}

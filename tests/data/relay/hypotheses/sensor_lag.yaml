mod: sensor_lag
title: "Sensor lag: the position sensor's filter is slower or faster than tau_s = 50 ms"
physics: "the sensor's filter capacitor or its mounting differs from nominal, so the angle the relay acts on lags the shaft by more or less, the drive reverses later or sooner and the cycle grows or shrinks"
inputs:
  sl_scale: {default: 1.0, range: [0.5, 10.0], neutral: 1.0, symbol: s_τ, unit: "1", description: "factor on the sensor's time constant tau_s"}
set:
  psx: {scale: 1/sl_scale}
  pss: {scale: 1/sl_scale}

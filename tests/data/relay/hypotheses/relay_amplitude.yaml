mod: relay_amplitude
title: "Relay amplitude: the relay puts more or less than ±U = ±10 V on the motor"
physics: "the relay's supply rail is higher or lower than nominal, so the motor is driven harder or softer in both directions and the recorded drive voltage is larger or smaller"
inputs:
  ua_scale: {default: 1.0, range: [0.5, 1.5], neutral: 1.0, symbol: s_U, unit: "1", description: "factor on the relay's output amplitude U"}
set:
  pu: {scale: ua_scale}

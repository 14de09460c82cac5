mod: res_scale
title: "Series resistance off its value (ESR, temperature)"
physics: "the winding and ESR or a warm resistor make the loop's resistance other than R, so the ringing decays faster or slower"
inputs:
  r_scale: {default: 1.0, range: [0.3, 3.0], neutral: 1.0, symbol: s_R, unit: "1", description: factor on R}
set:
  pr: {scale: r_scale}

mod: damping_scale
title: "Viscous damping: the damper drags more or less than c says"
physics: "the damper's viscous coefficient is other than its nominal value, so the oscillation decays faster or slower, exponentially"
inputs:
  c_scale: {default: 1.0, range: [0.2, 5.0], neutral: 1.0, symbol: s_c, unit: "1", description: factor on c}
set:
  pc: {scale: c_scale}

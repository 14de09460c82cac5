mod: viscous_friction
title: "Viscous friction: the bearings drag more or less than b says"
physics: "the bearings and seals drag the shaft more or less than the nominal b, so the shaft reaches a lower or higher speed on each swing and the cycle's amplitude changes"
inputs:
  vf_scale: {default: 1.0, range: [0.2, 5.0], neutral: 1.0, symbol: s_b, unit: "1", description: "factor on the viscous friction b"}
set:
  pa: {scale: vf_scale}

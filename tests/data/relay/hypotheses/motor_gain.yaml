mod: motor_gain
title: "Motor gain: the motor makes more or less torque per volt than K says"
physics: "the motor's torque constant (or the amplifier's gain behind the relay) differs from nominal, so the same relay voltage accelerates the load faster or slower"
inputs:
  kg_scale: {default: 1.0, range: [0.5, 2.0], neutral: 1.0, symbol: s_K, unit: "1", description: "factor on the torque constant K"}
set:
  pg: {scale: kg_scale}

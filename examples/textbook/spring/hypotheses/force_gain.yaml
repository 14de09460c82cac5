mod: force_gain
title: "Force-sensor gain error: the applied force is not the force recorded"
physics: "the load cell (or the actuator) reads the force off by a factor, so every response is scaled by the same factor while its frequency and decay are unchanged"
inputs:
  f_gain: {default: 1.0, range: [0.5, 1.5], neutral: 1.0, symbol: g_F, unit: "1", description: "true force / recorded force"}
set:
  pf: {scale: f_gain}

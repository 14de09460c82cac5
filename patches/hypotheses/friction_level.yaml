mod: friction_level
title: "Friction level: static and sliding friction scaled"
physics: "the bearing and packing friction is larger or smaller than Table I's coefficients give"
description: The bearing and packing friction (eq. 10) is larger or smaller than Table I's coefficients give, by one factor for T_s and T_c alike.
inputs:
  fr_scale: {default: 1.0, range: [0.1, 2.0], neutral: 1.0, symbol: scale, unit: "1", description: friction scale}
set:
  pot22: {scale: fr_scale/2}
  pot23: {scale: fr_scale/2}
  sum_ts: {inputs: [pot22*2, pot23*2]}

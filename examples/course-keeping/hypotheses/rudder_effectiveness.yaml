mod: rudder_effectiveness
title: "Rudder effectiveness: the rudder's yaw moment scaled"
physics: "the rudder turns the boat harder or softer than K′ says (its area, or the flow it sees at the stern)"
description: |
  The yaw moment per degree of rudder, N_δ, is larger or smaller than the Nomoto gain K′ = 0.65
  gives, by one factor. The disturbance, given as the rudder angle that cancels it, is a moment
  and is not scaled.
inputs:
  re_scale: {default: 1.0, range: [0.5, 1.6], neutral: 1.0, symbol: k, unit: "1", description: factor on N_δ}
set:
  pot_kd: {scale: re_scale}

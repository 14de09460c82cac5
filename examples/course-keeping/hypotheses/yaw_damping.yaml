mod: yaw_damping
title: "Yaw damping: the hull's damping in yaw scaled"
physics: "the hull resists turning more or less than the Nomoto constants say, so the boat settles faster or slower into a turn"
description: |
  In Nomoto's model T·ṙ + r = K·δ, with T = (I_z − N_ṙ)/N_r and K = N_δ/N_r, a yaw damping N_r
  larger by a factor s divides both T and K by s: the rudder's moment K/T is unchanged, and the
  damping term r/T grows by s. So the hypothesis scales the 1/T pot alone.
inputs:
  yd_scale: {default: 1.0, range: [0.4, 2.5], neutral: 1.0, symbol: s, unit: "1", description: factor on the yaw damping N_r}
set:
  pot_t: {scale: yd_scale}

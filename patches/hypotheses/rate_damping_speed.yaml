mod: rate_damping_speed
title: "Moving-stream damping: a torque −c0·(V/V0)·θ̇ (eqs. 39–42)"
description: Flat-plate damping of the rudders turning in the stream, proportional to ship speed; it vanishes at zero speed.
inputs:
  rds_c0: {default: 60000, unit: in-lbf/(deg/s), description: damping coefficient at V0}
add:
  hyp_rds: {kind: pot, input: inv25, expression: rds_c0*speed_ratio*theta_dot_max/(10*T_Fmax)}
connect:
  sum_td: [hyp_rds*10]

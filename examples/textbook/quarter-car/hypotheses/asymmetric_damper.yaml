mod: asymmetric_damper
title: "An asymmetric damper: rebound and compression coefficients differ from c_s"
physics: "the damper's valving resists extension (rebound) and compression with different coefficients, so the body settles differently after bumps up and down"
inputs:
  s_r: {default: 1.0, range: [0.4, 1.5], neutral: 1.0, symbol: s_r, unit: "1", description: "rebound coefficient / c_s"}
  s_c: {default: 1.0, range: [0.4, 1.5], neutral: 1.0, symbol: s_c, unit: "1", description: "compression coefficient / c_s"}
add:
  ad_zero: {kind: constant, value: 0}
  ad_comp: {kind: max, inputs: [nDV, ad_zero], description: "−min(ḋ, 0)/2: compression speed"}
  ad_reb:  {kind: min, inputs: [nDV, ad_zero], description: "−max(ḋ, 0)/2: rebound speed, negated"}
  ad_pcr:  {kind: pot, input: ad_reb, expression: c_s*2/4500, scale: s_r, description: "rebound c_r·Vfs/Ffs"}
set:
  pcd: {input: ad_comp, scale: s_c}
connect:
  FS: [ad_pcr]

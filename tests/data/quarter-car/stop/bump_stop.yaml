mod: bump_stop
title: "A bump stop: a stiff rubber spring that meets the suspension in compression beyond a clearance"
physics: "once the suspension compresses past its clearance the bump stop adds a stiff spring, so big bumps kick the body harder and the travel is cut short"
inputs:
  kb:   {default: 0, range: [0, 300000], neutral: 0, symbol: k_b, unit: N/m, description: "the bump stop's stiffness"}
  dlim: {default: 0.1, range: [0.01, 0.1], neutral: 0.1, symbol: d_lim, unit: m, description: "the compression at which it engages (0.1: never)"}
add:
  bs_zero: {kind: constant, value: 0}
  bs_clr:  {kind: constant, value: -dlim/0.1}
  bs_sum:  {kind: summer, inputs: [NT, bs_clr], description: "(d + d_lim)/0.1"}
  bs_min:  {kind: min, inputs: [bs_sum, bs_zero], description: "min(d + d_lim, 0)/0.1"}
  bs_neg:  {kind: inverter, input: bs_min}
  bs_pot:  {kind: pot, input: bs_neg, expression: kb*0.1/4500/10}
connect:
  FS: [bs_pot*10]

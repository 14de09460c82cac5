mod: frictionless
title: Frictionless load (T_F = 0), as for Figure 9
description: |
  The friction logic is switched out: the electronic switches that select the friction torque
  are held, so θ̈ = (T_P + T_H)/I whatever θ̇ and T_d are.
source: Wessman 1972, Figure 9
set:
  sw_g: {control: ref}      # always the "sliding" branch: T_d alone
  sw_h: {control: ref_neg}  # never the sliding friction −T_c·sgnθ̇

mod: uncompensated_actuator
title: "Uncompensated ram: unequal piston areas, area ratio φ"
physics: "the rod takes area from one side of the ram piston, so the gear extends faster than it retracts"
description: |
  The real ram has unequal areas (the thesis, chapters III and IV): full bore A on the side that
  drives the rudder positive, A/φ on the rod side. With P_L = P1 − P2/φ and a symmetric valve the
  flow is eq. 5 times g = √(2φ³/(1 + φ³)), with Ps/φ for Ps while retracting
  (patches/mods/uncompensated-actuator.yaml has the derivation). φ = 1 is the compensated
  baseline; 2 is the common differential cylinder; catalogue ratios run to about 2.5.
source: "Wessman 1972, ch. III–IV (no ratio given); valvehydraulic.info (2:1 differential cylinder); fluidpower.pro (cylinder area ratio)"
inputs:
  ua_phi: {default: 1.0, range: [1.0, 2.5], neutral: 1.0, symbol: φ, unit: "1", description: "area ratio φ = full bore / annulus"}
add:
  ua_r:  {kind: pot, input: ref, expression: 1/ua_phi}
  ua_ps: {kind: switch, control: cmp_z, positive: ref, negative: ua_r, description: "supply term: 1 extending, 1/φ retracting"}
set:
  pot12: {input: ua_ps}
  pot10: {scale: "sqrt(2*ua_phi^3/(1 + ua_phi^3))"}

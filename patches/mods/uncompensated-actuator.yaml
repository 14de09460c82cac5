mod: uncompensated-actuator
title: Uncompensated (unequal-area) ram — area ratio φ = 2, full bore on the side that moves the rudder positive
description: |
  Chapter IV's first recommendation: the thesis learned that the real ram is uncompensated
  (unequal areas on the two sides of the piston) where the simulation assumed equal areas.
  Here the full bore A = 80 in² (Table I) faces the chamber that drives the rudder positive and
  the rod side has A/φ. The load pressure is P_L = P1 − P2/φ (so T_P = L·A·P_L·cosθ, eq. 6 and
  eq. 7a keep A and K6), and the valve is the baseline's symmetric critically-centred spool. With
  the two chamber flows in the ratio of the areas (Q2 = Q1/φ extending, Q1 = φ·Q2 retracting,
  the oil taken as incompressible for the split), the two metering orifices give
    extending (z″ > 0):  Q = g·K5·z_max·z″·√(Ps − P_L)
    retracting (z″ < 0): Q = g·K5·z_max·z″·√(Ps/φ + P_L),   g = √(2φ³/(1 + φ³)),
  which is eq. 5 at φ = 1 (g = 1; p_max = 2·Ps is the symmetric valve's split). So the ram
  extends faster than the compensated one (g = 1.33 at φ = 2) and retracts √φ slower than it
  extends, as a valve-controlled differential cylinder does. Patched as pot 12's supply term
  switched by sgn z″ (pot ua_r = 1/φ on the retracting throw) and g folded into pot 10.
source: |
  Wessman 1972, chapter III (the actuator "was in reality uncompensated; i.e., unequal areas")
  and chapter IV ("uncompensated actuator models"); the thesis gives no area ratio. φ = 2 is the
  common differential cylinder ("a full bore/annulus ratio of 2:1 … known as a differential
  cylinder", valvehydraulic.info, Hydraulic regeneration circuit); catalogue ratios run from about
  1.25 to 2.5 (fluidpower.pro, Cylinder's area ratio: 4 in bore, 2.5 in rod gives 1.64). The
  orifice equations are the standard ones for a symmetric valve on a differential cylinder
  (Delta Motion, "Why a cylinder extends faster than it retracts").
parameters:
  ua_phi: {value: 2.0, unit: "1", description: "area ratio φ = full bore / annulus"}
add:
  ua_r:  {kind: pot, input: ref, expression: 1/ua_phi, description: "1/φ: the supply term while retracting"}
  ua_ps: {kind: switch, control: cmp_z, positive: ref, negative: ua_r, description: "Ps/p_max scale: 1 extending, 1/φ retracting"}
set:
  pot12: {input: ua_ps}
  pot10: {setting: ~, expression: "Q_max/(10*P_Lmax*(K6 + A^2/K12))*sqrt(2*ua_phi^3/(1 + ua_phi^3))"}

mod: crosshead
title: Crosshead dashpot without axial holes — equivalent to pot 33 = 0.00412
description: |
  The crosshead sliding in its sleeve with no axial holes pumps oil and resists with
  T_CH = 7.48·10³·ẏ in-lbf (ẏ in in/s), which the thesis states is equivalent to pot 33 =
  0.00412: small. With the real 1-inch holes it is essentially zero. The equivalence is the
  thesis's number; it is entered as the setting.
source: Wessman 1972, crosshead damping section and Figure 14
add:
  pot33: {kind: pot, input: inv25, setting: 0.00412, note: "the thesis's equivalent of T_CH = 7.48·10³·ẏ"}
  scale33: {kind: pot, input: pot33, setting: 0.7804, expression: "100*I*theta_dot_max/(10*T_Fmax)", description: "torque units: pot33·100·I·θ̇max is in-lbf, into T_d in units of T_Fmax"}
connect:
  sum_td: [scale33*10]   # into T_d: the friction logic sees the added torque (eq. 9)

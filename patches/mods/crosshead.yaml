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
connect:
  sum_acc: [pot33*10]

mod: eq7-as-written
title: Equation 7 as written — Q = −A·ẏ + K6·Ṗ_L (the sign of the ram's displacement flow reversed)
description: |
  The thesis found the continuity equation written as Q = −A·ẏ + K6·Ṗ_L and corrected it to
  (7a), Q = A·ẏ + K6·Ṗ_L, from the geometry of Figure 1: a positive flow moves the ram
  positively, and with no flow a positive ẏ lowers the load pressure. The Figure 4 program
  already implemented (7a); this mod wires the equation as written instead, for comparison:
  an inverter puts −cosθ·θ̇n into pot 11, so the oil the moving ram displaces raises the load
  pressure instead of relieving it. It applies to the baseline and to the program as
  communicated alike. Only the L·cosθ·θ̇ part of ẏ is flipped, as the program forms it; the
  resilience part A·Ṗ_L/K12 lives in pots 10 and 11's denominators, where the written eq. 7
  carried through eq. 6 would make K6 + A²/K12 into K6 − A²/K12 (the pots as sent dropped it).
source: Wessman 1972, the check of the governing equations (seed lines ~6990–7030)
add:
  inv_c: {kind: inverter, input: mul_c, description: "−cosθ·θ̇n: the sign error of eq. 7 as written"}
set:
  pot11: {input: inv_c}

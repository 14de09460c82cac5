patch: fig4-as-communicated
title: Figure 4 as first communicated — pots 10, 11 with K6 alone, gain 20, eq. 7 sign error
description: |
  The program as the NSRDC first sent it to the thesis: pots 10 and 11 computed with K6 in the
  denominator instead of K6 + A²/K12, pot 11 on a gain of 20 into integrator 9, and eq. 7 sent
  as Q = −A·ẏ + K6·Ṗ_L (the flow the moving ram displaces enters with the wrong sign). With
  these the first duplication overloaded and failed. Everything else is the baseline.
source: Wessman 1972, Table II footnotes and the text on the first duplication attempt
base: fig4-baseline.yaml
components:
  pot10: {kind: pot, input: mul_q, setting: 0.6197, expression: Q_max/(10*K6*P_Lmax)}
  pot11: {kind: pot, input: inv_c, setting: 0.4654, expression: A*L*theta_dot_max*(pi/180)/(20*K6*P_Lmax)}
  inv_c: {kind: inverter, input: mul_c, description: "−cosθ·θ̇n: the sign error of eq. 7 as communicated"}
  int9:  {kind: integrator, inputs: [pot10*10, pot11*20], description: P = P_L/P_Lmax}

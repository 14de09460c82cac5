patch: fig4-as-communicated
title: Figure 4 as first communicated — pots 10 and 11 with K6 alone, pot 11 on a gain of 20
description: |
  The Figure 4 program as the NSRDC first sent it to the thesis: pots 10 and 11 computed with
  K6 alone in the denominator instead of K6 + A²/K12, and pot 11 on a gain of 20 into
  integrator 9 instead of 10. Nothing else differs from the baseline. The thesis: "except for
  the two potentiometer settings, the analog program (Fig. 4) appeared to accurately represent
  the verified governing equations", so the program already implemented the correct
  continuity equation (7a); the sign error of the *written* eq. 7 is a separate case,
  `mods/eq7-as-written.yaml`. The thesis calls the pots' omission "the primary reason for the
  initial failure to duplicate the baseline simulation".
source: Wessman 1972, Table II footnotes and the text on the first duplication attempt (seed lines ~6990–7100)
base: fig4-baseline.yaml
components:
  pot10: {kind: pot, input: mul_q, setting: 0.6197, expression: Q_max/(10*K6*P_Lmax)}
  pot11: {kind: pot, input: mul_c, setting: 0.4654, expression: A*L*theta_dot_max*(pi/180)/(20*K6*P_Lmax)}
  int9:  {kind: integrator, inputs: [pot10*10, pot11*20], description: "P = P_L/P_Lmax (pot 11 on a gain of 20, as sent)"}

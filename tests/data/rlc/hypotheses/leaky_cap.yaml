mod: leaky_cap
title: "Leaky capacitor: a conductance G across C"
physics: "the dielectric leaks, so the capacitor discharges through G and settles below the source voltage"
inputs:
  g_leak: {default: 0, range: [0, 0.05], neutral: 0, symbol: G, unit: S, description: "parallel leakage conductance"}
add:
  lk_p: {kind: pot, input: VC, expression: 10*g_leak/10, description: "G/(Cβ) on VC"}
connect:
  VC: [lk_p*10]

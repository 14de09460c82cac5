mod: source_res
title: "A source with internal resistance R_s"
physics: "the generator has an output resistance R_s in series, so the loop's damping is R + R_s"
inputs:
  r_s: {default: 0, range: [0, 10], neutral: 0, symbol: R_s, unit: ohm, description: "source resistance"}
add:
  sr_p: {kind: pot, input: I, expression: r_s/(1000*L)/10, description: "R_s/L"}
connect:
  I: [sr_p*10]

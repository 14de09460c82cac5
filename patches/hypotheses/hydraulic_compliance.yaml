mod: hydraulic_compliance
title: "Hydraulic compliance: K6 scaled"
physics: "entrained air or hose expansion makes the trapped oil softer or stiffer than K6"
description: The trapped oil is stiffer or softer than K6 says (entrained air, hose expansion), which moves the pressure resonance of the ram.
inputs:
  hc_scale: {default: 1.0, range: [0.4, 3.0], neutral: 1.0, symbol: scale, unit: "1", description: factor on K6}
set:
  pot10: {scale: (K6 + A^2/K12)/(K6*hc_scale + A^2/K12)}
  pot11: {scale: (K6 + A^2/K12)/(K6*hc_scale + A^2/K12)}

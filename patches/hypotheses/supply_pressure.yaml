mod: supply_pressure
title: "Supply pressure: Ps differs from 3,000 psi"
physics: "the pump delivers another pressure than 3,000 psi, which scales the valve's flow and the slewing rate"
description: The pump delivers a different pressure than Table I's, which scales the valve's flow and so the slewing rate.
inputs:
  sp_ps: {default: 3000, range: [1500, 5500], neutral: 3000, symbol: Ps, unit: "psi", description: supply pressure Ps}
set:
  pot12: {scale: sp_ps/Ps}

mod: supply_pressure
title: "Supply pressure: Ps differs from 3,000 psi"
description: The pump delivers a different pressure than Table I's, which scales the valve's flow and so the slewing rate.
inputs:
  sp_ps: {default: 3000, unit: psi, description: supply pressure Ps}
set:
  pot12: {setting: ~, expression: sp_ps/p_max}

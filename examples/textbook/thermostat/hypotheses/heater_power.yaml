mod: heater_power
title: "Heater power: the element delivers more or less than P says"
physics: "the heater's resistance or supply voltage differs from nominal, so the block heats faster or slower while the thermostat is on, and cools as before"
inputs:
  hp_scale: {default: 1.0, range: [0.5, 1.5], neutral: 1.0, symbol: s_P, unit: "1", description: "factor on the heater power P"}
set:
  ph: {scale: hp_scale}

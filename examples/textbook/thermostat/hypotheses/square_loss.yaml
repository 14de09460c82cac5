mod: square_loss
title: "A loss growing as the square of the temperature rise (radiation/convection, simplified)"
physics: "besides conduction G·(T − Ta), the block loses k2·(T − Ta)² by radiation and natural convection, so it heats more slowly and cools faster the hotter it is"
inputs:
  k2: {default: 0, range: [0, 0.05], neutral: 0, symbol: k₂, unit: W/K², description: "the quadratic loss coefficient"}
add:
  sl_d:   {kind: summer, inputs: [X, amb*-1], description: "−(X − Ta/100)"}
  sl_d2:  {kind: function, function: square, input: sl_d, description: "(X − Ta/100)²"}
  sl_pot: {kind: pot, input: sl_d2, expression: k2*100/C*10, description: "k2·(100 °C)²/(100 °C·C), ×1/β"}
connect:
  X: [sl_pot]

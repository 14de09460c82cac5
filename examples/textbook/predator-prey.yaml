patch: predator-prey
title: Predator and prey (Lotka–Volterra) — ẋ = x − xy, ẏ = xy − y
description: |
  Prey x and predators y from (1.5, 0.5): closed orbits around (1, 1) on which
  V = x − ln x + y − ln y stays constant. Machine units X = x/2.5, Y = y/2.5; one multiplier.
  tests/textbook.rs holds the run to an independent integration and to V.
components:
  xy: {kind: multiplier, inputs: [X, Y]}
  X: {kind: integrator, inputs: [X*-1, xy*2.5], ic: -0.6}        # Ẋ = X − 2.5·XY
  Y: {kind: integrator, inputs: [xy*-2.5, Y], ic: -0.2}          # Ẏ = 2.5·XY − Y
pens:
  - {id: prey, label: prey, signal: X, full_scale: 2.5, unit: "1"}
  - {id: predators, label: predators, signal: Y, full_scale: 2.5, unit: "1"}
run: {t_end: 20, dt: 0.001, sample: 0.01}

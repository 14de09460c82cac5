mod: spring_gap
title: "A spring with play"
description: "no force within ±0.02 m of the rest position (a dead zone on x), which the catalogue of examples/textbook/spring/hypotheses cannot express"
add:
  sg_dz: {kind: dead_zone, input: nX, width: 0.04}
set:
  pk: {input: sg_dz}

mod: a pen the patch has
add:
  int2: {kind: integrator, inputs: [ref]}
pens:
  - {id: p1, signal: pot1}

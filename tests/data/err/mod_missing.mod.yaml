mod: bad-mod
add:
  pot2: {kind: pot, input: int1, setting: 0.1}
  pot1: {kind: pot, input: ref, setting: 0.2}
connect:
  int2: [pot2]
set:
  pott1: {setting: 0.3}

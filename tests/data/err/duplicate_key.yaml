# A key given twice: YAML would keep one silently.
components:
  ref: {kind: constant, value: 1}
  pot1: {kind: pot, input: ref, setting: 0.5, setting: 0.25}
  int1:
    kind: integrator
    inputs: [pot1]
    ic: 0.1
    ic: 0.2
run: {t_end: 1, dt: 0.001, t_end: 2}

parameters: ../../../patches/table1.yaml
components:
  ref: {kind: constant, value: 1}
  pot1: {kind: pot, input: ref, setting: 0.5, expression: K1*theta_max/(100*K2*x_mx)}
  pot2: {kind: pot, input: ref, setting: 0.5, expression: K1*(theta_max}
  pot3: {kind: pot, input: ref, setting: 0.5, expression: sqr(K1)}

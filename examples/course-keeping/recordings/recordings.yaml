# Written by `patchboard synth`.
patch: "../ideal.yaml"
runs:
  - name: "turn5"
    file: "turn5.csv"
    inputs:
      psi_d: {steps: [[2, 5]]}
      disturbance: {steps: [[0, 0]]}
  - name: "gust"
    file: "gust.csv"
    inputs:
      disturbance: {steps: [[0, 2], [20, -3]]}
  - name: "turn-4_sharp"
    file: "turn-4_sharp.csv"
    inputs:
      k_e: 2
      k_v: 1
      psi_d: {steps: [[2, -4]]}
      disturbance: {steps: [[0, 1]]}

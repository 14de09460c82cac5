patch: rlc.yaml
# Five 30 ms runs of a series RLC circuit (a helper's, patched from the docs), one held out.
channels: [i, v_c]
runs:
  - {name: step4, duration: 0.03, inputs: {u: {steps: [[0.001, 4]]}}}
  - {name: step12, duration: 0.03, inputs: {u: {steps: [[0.001, 12]]}}}
  - {name: pulse8, duration: 0.03, inputs: {u: {steps: [[0.001, 8], [0.012, 0]]}}}
  - {name: square10, duration: 0.03, inputs: {u: {steps: [[0.001, 10], [0.011, -10], [0.021, 0]]}}}
  - {name: val6, duration: 0.03, role: validation, inputs: {u: {steps: [[0.001, -6], [0.015, 6]]}}}

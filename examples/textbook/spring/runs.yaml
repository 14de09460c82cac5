# Four 10 s runs of ../spring-mass-damper-si.yaml for `patchboard synth`: steps of the force.
patch: ../spring-mass-damper-si.yaml
channels: [x, v]
runs:
  - {name: step10, duration: 10, inputs: {F: {steps: [[0.5, 10]]}}}
  - {name: step5, duration: 10, inputs: {F: {steps: [[0.5, 5]]}}}
  - {name: updown, duration: 10, inputs: {F: {steps: [[0.5, -8], [5, 4]]}}}
  - {name: big, duration: 10, inputs: {F: {steps: [[0.5, 11], [6, 0]]}}}

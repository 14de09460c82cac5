# Runs for `patchboard synth` on the course-keeping autopilot with the ideal rudder
# (ideal.yaml): a heading change, a disturbance and a sharper controller, 40 s each.
# The same format as a recording set's manifest (docs/diagnosis.md), with a `duration` per run.
patch: ideal.yaml
channels: [psi, delta]
runs:
  - {name: turn5, duration: 40, inputs: {psi_d: {steps: [[2, 5.0]]}, disturbance: {steps: [[0, 0.0]]}}}
  - {name: gust, duration: 40, inputs: {disturbance: {steps: [[0, 2.0], [20, -3.0]]}}}
  - {name: turn-4_sharp, duration: 40, inputs: {k_e: 2.0, k_v: 1.0, psi_d: {steps: [[2, -4.0]]}, disturbance: {steps: [[0, 1.0]]}}}

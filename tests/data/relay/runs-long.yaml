# Three 45 s runs (about 20 relay cycles) of relay-servo.yaml, one with a setpoint step.
patch: relay-servo.yaml
channels: [theta, u]
runs:
  - {name: r10_from0,  duration: 45, inputs: {r: 10, th0: 0}}
  - {name: rm15_from5, duration: 45, inputs: {r: -15, th0: 5}}
  - {name: step_5_m10, duration: 45, inputs: {r: {steps: [[0, 5], [22, -10]]}, th0: 20}}

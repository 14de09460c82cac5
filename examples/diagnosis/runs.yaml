# Runs for `patchboard synth`: three orders at two ship speeds, 8 s each, the order at 0.5 s.
channels: [theta, theta_dot, p_l]
runs:
  - {name: step35_v100, speed_ratio: 1.0, duration: 8, command: {steps: [[0.5, 35.0]]}}
  - {name: step15_v060, speed_ratio: 0.6, duration: 8, command: {steps: [[0.5, 15.0]]}}
  - {name: step-20_v100, speed_ratio: 1.0, duration: 8, command: {steps: [[0.5, -20.0]]}}

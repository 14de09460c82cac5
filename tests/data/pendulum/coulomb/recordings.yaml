# made by `python3 make_recordings.py coulomb 0.08 1`
patch: ../../../../examples/textbook/pendulum-driven.yaml
units: {theta: deg, theta_dot: rad/s}
runs:
  - name: u3
    file: u3.csv
    role: estimation
    inputs:
      u: {steps: [[0.5, 3.0]]}
  - name: u5
    file: u5.csv
    role: estimation
    inputs:
      u: {steps: [[0.5, 5.0]]}
  - name: u6_5
    file: u6_5.csv
    role: estimation
    inputs:
      u: {steps: [[0.5, 6.5]]}
  - name: u4
    file: u4.csv
    role: validation
    inputs:
      u: {steps: [[0.5, 4.0]]}

# made by `python3 make_sets.py bump bump 12` (hidden: {'kb': 80000.0, 'dlim': 0.03})
patch: ../../../../examples/textbook/quarter-car.yaml
units: {a_s: m/s^2, z_s: m, travel: m}
runs:
  - name: step5
    file: step5.csv
    role: estimation
    inputs:
      road: {ramp: [[0.5, 0], [0.55, 0.05]]}
  - name: bump4
    file: bump4.csv
    role: estimation
    inputs:
      road: {ramp: [[0.5, 0], [0.55, 0.04], [0.65, 0.04], [0.7, 0]]}
  - name: down4
    file: down4.csv
    role: estimation
    inputs:
      road: {ramp: [[0.5, 0], [0.54, -0.04]]}
  - name: updown
    file: updown.csv
    role: validation
    inputs:
      road: {ramp: [[0.5, 0], [0.54, 0.045], [2.0, 0.045], [2.04, 0]]}

# The four runs of examples/textbook/thermostat/runs.yaml with the heater's on/off state
# recorded beside the thermometer.
patch: ../../../examples/textbook/thermostat.yaml
channels: [Ts, heater]
runs:
  - {name: sp60_from20, duration: 400, inputs: {sp: 60, T0: 20}}
  - {name: sp45_from20, duration: 400, inputs: {sp: 45, T0: 20}}
  - {name: sp75_from30, duration: 400, inputs: {sp: 75, T0: 30}}
  - {name: sp50_from80, duration: 400, inputs: {sp: 50, T0: 80}}

# Four 400 s runs of ../thermostat.yaml for `patchboard synth`: setpoints and starting
# temperatures, the sensor's reading recorded.
patch: ../thermostat.yaml
channels: [Ts]
runs:
  - {name: sp60_from20, duration: 400, inputs: {sp: 60, T0: 20}}
  - {name: sp45_from20, duration: 400, inputs: {sp: 45, T0: 20}}
  - {name: sp75_from30, duration: 400, inputs: {sp: 75, T0: 30}}
  - {name: sp50_from80, duration: 400, inputs: {sp: 50, T0: 80}}

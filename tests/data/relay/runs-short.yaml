# Four 6 s runs (about 2–3 relay cycles after the approach) of relay-servo.yaml (a helper's
# patch of a relay-feedback position servo, tests/diagnosis/relay.rs).
patch: relay-servo.yaml
channels: [theta, u]
runs:
  - {name: r10_from0,   duration: 6, inputs: {r: 10, th0: 0}}
  - {name: rm15_from5,  duration: 6, inputs: {r: -15, th0: 5}}
  - {name: r25_fromm10, duration: 6, inputs: {r: 25, th0: -10}}
  - {name: r0_from20,   duration: 6, inputs: {r: 0, th0: 20}}

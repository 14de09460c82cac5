components:
  ref: {kind: constant, value: 0.5}
  sh1: {kind: sample_hold, input: ref, period: 1e-300}
  sh2: {kind: sample_hold, input: ref, period: 0}
  sh3: {kind: sample_hold, input: ref, period: 1e-9}

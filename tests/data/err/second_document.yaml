components:
  ref: {kind: constant, value: 1}
---
components:
  other: {kind: constant, value: 0.5}

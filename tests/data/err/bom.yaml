# A byte-order mark first (as some Windows editors save): read as UTF-8 text.
components:
  ref: {kind: constant, value: 1}

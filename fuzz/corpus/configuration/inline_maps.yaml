contact:
  offset: {mode: fixed, value: [1, 2, 3, 0.1, 0.2, 0.3]}

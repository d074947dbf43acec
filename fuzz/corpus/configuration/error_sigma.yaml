differentiator:
  model: constant_jerk
  sigma: error
  motion_bandwidth: 3.5
load:
  mass: 25.0
  com: [0.0, 0.0, 0.15]
  uncertainty: {relative: 0.02, propagation: quadrature}

# The paper's filters, contact chain and threshold (Farsoni et al., RA-L 2017, Sec. III–V): the
# constant-acceleration Kalman filter and additive-quaternion EKF with Sec. V's noise, the raw
# contact estimate through a 4th-order 2.5 Hz Butterworth low-pass alone, and Eq. 31–32 as printed
# (2 % load uncertainty, F_min = [0.4, 0.4, 0.4, 0.1, 0.1, 0.1], 2σ of the Kalman filters) without
# the terms the paper leaves out. Every other key keeps config/default.yaml's value.
differentiator:
  model: paper
  sigma: filter
  angular:
    filter: ekf
load:
  uncertainty:
    propagation: quadrature
sensor:
  noise_std: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
contact:
  filter:
    median_window: 0.0
    rate_limit: [.inf, .inf, .inf, .inf, .inf, .inf]
  low_pass:
    type: butterworth
    order: 4
    cutoff: 2.5
  orientation_std: 0.0
  relative_to_offset: false
  propagation: quadrature
  threshold_hold: false

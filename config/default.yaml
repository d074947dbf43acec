# loadcomp configuration: every key with its default (the paper's Sec. V values).
# Every key is optional; a key left out keeps the default shown here.
# Reference: docs/configuration.md. Units are SI; frames are named per key.

# Hz, nominal rate of the filter and control loop. Sets differentiator.nominal_dt = 1/rate,
# the step at which the process noises below are given. > 0.
rate: 500

# m/s², gravity acceleration in the robot base frame.
gravity: [0.0, 0.0, -9.81]

# The F/T sensor frame in the robot flange frame (fixed, from the mounting drawing).
flange_to_sensor:
  translation: [0.0, 0.0, 0.0]    # m, p_flange_sensor, flange axes
  rotation: [1.0, 0.0, 0.0, 0.0]  # q_flange_sensor, (w, x, y, z), unit (|norm - 1| <= 1e-6)

# Pose differentiator: velocities and accelerations of the sensor frame (paper Sec. III).
differentiator:
  max_dt: 0.5                        # s, a longer gap between samples restarts the filters; >= 1/rate
  quaternion_norm_tolerance: 1.0e-3  # |norm - 1| of a reported flange quaternion above this rejects the sample; in (0, 0.5)

  # Linear Kalman filter on p_base_sensor (Eq. 14-22), state [p, v, a] in base axes.
  linear:
    # diag(Q_l) per nominal step, order [p_x p_y p_z v_x v_y v_z a_x a_y a_z]
    # (m², m²/s², m²/s⁴); >= 0.
    process_noise: [0.0, 0.0, 0.0, 1.0e-6, 1.0e-6, 1.0e-6, 1.0e-2, 1.0e-2, 1.0e-2]
    # diag(R_l), variance of the measured position per axis (m²); > 0.
    measurement_noise: [1.0e-10, 1.0e-10, 1.0e-10]
    initial_velocity_std: 1.0        # m/s, prior σ of v at (re)start; > 0
    initial_acceleration_std: 10.0   # m/s², prior σ of a at (re)start; > 0

  # Quaternion EKF on q_base_sensor (Eq. 23-27), state [q, ω, ω̇], ω and ω̇ in sensor axes.
  angular:
    # diag(Q_a) per nominal step, order [q_w q_x q_y q_z ω_x ω_y ω_z ω̇_x ω̇_y ω̇_z]
    # (1, rad²/s², rad²/s⁴); >= 0.
    process_noise: [0.0, 0.0, 0.0, 0.0, 1.0e-6, 1.0e-6, 1.0e-6, 1.0e-2, 1.0e-2, 1.0e-2]
    # diag(R_a), variance of each measured quaternion coefficient (w, x, y, z); > 0.
    measurement_noise: [1.0e-10, 1.0e-10, 1.0e-10, 1.0e-10]
    initial_omega_std: 1.0           # rad/s, prior σ of ω at (re)start; > 0
    initial_domega_std: 10.0         # rad/s², prior σ of ω̇ at (re)start; > 0

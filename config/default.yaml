# loadcomp configuration: every key with its default. config/paper.yaml selects the paper's filters,
# contact chain and threshold (Sec. III–V).
# Every key is optional; a key left out keeps the default shown here.
# Reference: docs/configuration.md. Units are SI; frames are named per key.

# Hz, nominal rate of the filter and control loop. Sets differentiator.nominal_dt = 1/rate
# (every process noise below is per second and does not depend on it) and the sample rate of
# contact.low_pass. > 0.
rate: 500

# m/s², gravity acceleration in the robot base frame: the only source of gravity (the load
# compensation, Eq. 28, rotates it into the sensor frame).
gravity: [0.0, 0.0, -9.81]

# The F/T sensor frame in the robot flange frame (fixed, from the mounting drawing).
flange_to_sensor:
  translation: [0.0, 0.0, 0.0]    # m, p_flange_sensor, flange axes
  rotation: [1.0, 0.0, 0.0, 0.0]  # q_flange_sensor, (w, x, y, z), unit (|norm - 1| <= 1e-3, normalised)

# Pose differentiator: velocities and accelerations of the sensor frame and their σ (paper
# Sec. III). Reference and measurements: docs/estimation.md.
differentiator:
  # Kinematic model of both filters:
  #   paper:                 constant acceleration, the paper's diagonal Q (Sec. V) per second;
  #                          with angular.filter: ekf it reproduces the paper at 500 Hz
  #   constant_acceleration: constant acceleration driven by white jerk (exactly discretised)
  #   constant_jerk:         [p, v, a, j] and [q, ω, ω̇, ω̈] driven by white snap (exactly discretised)
  # The default is the most accurate (docs/estimation.md); config/paper.yaml selects the paper's.
  model: constant_jerk
  max_dt: 0.5                        # s, a longer gap between samples restarts the filters; >= 1/rate
  # What the σ of the estimates (the thresholds' input, Eq. 31) describes:
  #   filter: √diag(P) of the filters, as in the paper (their fictitious process noise);
  #   error:  what the estimate is off by: the pose noise's share plus a bound of the lag that
  #           grows with the estimated jerk (model: constant_jerk only).
  # Default: error with model constant_jerk, filter with the others.
  sigma: error
  motion_bandwidth: 5.0              # Hz (sigma: error), highest frequency of the motion whose lag σ bounds; > 0, < rate/2

  # Position filter on p_base_sensor, state [p, v, a (, j)] per base axis [x, y, z].
  linear:
    # R_l, variance of the reported position per axis (m²), every model; > 0.
    measurement_noise: [1.0e-10, 1.0e-10, 1.0e-10]
    initial_velocity_std: 1.0        # m/s, prior σ of v at (re)start; > 0
    initial_acceleration_std: 10.0   # m/s², prior σ of a at (re)start; > 0
    initial_jerk_std: 10.0           # m/s³, prior σ of j at (re)start (constant_jerk); > 0
    paper:
      # diag(Q_l) per second, [p_x p_y p_z v_x v_y v_z a_x a_y a_z] (m²/s, m²/s³, m²/s⁵),
      # Q = Δt·diag: Sec. V's per-step values (0, 1e-6, 1e-2) ÷ 2 ms. >= 0.
      process_noise: [0.0, 0.0, 0.0, 5.0e-4, 5.0e-4, 5.0e-4, 5.0, 5.0, 5.0]
    constant_acceleration:
      jerk_psd: [2.0, 2.0, 2.0]      # m²/s⁵, PSD of the white jerk per axis; > 0
    constant_jerk:
      snap_psd: [200.0, 200.0, 200.0]  # m²/s⁷, PSD of the white snap per axis; > 0
      # m²/s⁵, PSD of a white jerk added on ȧ; >= 0. Positive values lower the +6.5 dB gain
      # peak of â near 10 Hz at a cost in accuracy (docs/estimation.md).
      jerk_psd: [0.0, 0.0, 0.0]

  # Orientation filter on q_base_sensor, rates in sensor axes [x, y, z].
  angular:
    # ekf:  the paper's additive-quaternion EKF (Eq. 23-27), model paper only;
    # eskf: error-state EKF on SO(3) (nominal quaternion + rotation error);
    # ukf:  unscented filter on SO(3) (sigma points through exp/log).
    # Default: eskf; ekf when model is paper (and no IMU is enabled).
    filter: eskf
    # ekf: diag(R_a), variance of each measured quaternion coefficient (w, x, y, z); > 0.
    measurement_noise: [1.0e-10, 1.0e-10, 1.0e-10, 1.0e-10]
    # eskf, ukf: variance of the reported orientation's rotation-vector error per sensor axis
    # (rad²); > 0. (A coefficient variance σ² of the ekf is a rotation variance 4σ².)
    rotation_noise: [1.0e-10, 1.0e-10, 1.0e-10]
    initial_omega_std: 1.0           # rad/s, prior σ of ω at (re)start; > 0
    initial_domega_std: 10.0         # rad/s², prior σ of ω̇ at (re)start; > 0
    initial_ddomega_std: 10.0        # rad/s³, prior σ of ω̈ at (re)start (constant_jerk); > 0
    paper:
      # diag(Q_a) per second, [q_w q_x q_y q_z ω_x ω_y ω_z ω̇_x ω̇_y ω̇_z] (1/s, rad²/s³,
      # rad²/s⁵): Sec. V's per-step values ÷ 2 ms. eskf/ukf use 4·q_x, 4·q_y, 4·q_z for the
      # rotation error. >= 0.
      process_noise: [0.0, 0.0, 0.0, 0.0, 5.0e-4, 5.0e-4, 5.0e-4, 5.0, 5.0, 5.0]
    constant_acceleration:
      jerk_psd: [10.0, 10.0, 10.0]   # rad²/s⁵, PSD of the white angular jerk per axis; > 0
    constant_jerk:
      # rad²/s⁷, PSD of the white angular snap (d³ω/dt³, the rate of ω̈) per axis; > 0.
      snap_psd: [1000.0, 1000.0, 1000.0]
      jerk_psd: [0.0, 0.0, 0.0]      # rad²/s⁵, PSD of a white jerk added on ω̈; >= 0

  # The robot's position loop: with enabled, the flange references sent to the robot (the
  # pipeline's own; replay's columns ref_px … ref_qz) drive a model of the loop, and the filters
  # above estimate only what it does not predict (docs/estimation.md). Per axis
  # G(s) = ω_n² e^(−sτ) / (s² + 2ζω_n s + ω_n²), ω_n = 2π·natural_frequency, behind an
  # interpolator that moves to each reference over one cycle. `loadcomp identify-servo` fits
  # this section to a log.
  servo:
    enabled: false
    natural_frequency: 15.0          # Hz; > 0
    damping_ratio: 1.0               # ζ; > 0
    delay: 0.0                       # s, τ, from sending a reference to the move toward it; [0, 0.1]

  # An IMU rigidly on the sensor or the load: with enabled, its gyro and accelerometer samples
  # (the pipeline's imu(); replay's columns imu_gx … imu_az, IMU axes) are two more measurements
  # of the filters (ω and a), their biases estimated against the pose (docs/estimation.md).
  # Needs angular.filter eskf or ukf (the default when enabled and filter is not given).
  # Defaults: a BMI088-class MEMS IMU at the sensor origin in sensor axes.
  imu:
    enabled: false
    sensor_to_imu:                   # the IMU frame in the sensor frame (from the drawing)
      translation: [0.0, 0.0, 0.0]   # m, p_sensor_imu, sensor axes: the lever arm
      rotation: [1.0, 0.0, 0.0, 0.0] # q_sensor_imu, (w, x, y, z), unit (|norm - 1| <= 1e-3)
    rate: 1000.0                     # Hz, the IMU's output rate (noise bandwidth rate/2); > 0
    max_age: 0.01                    # s, older samples are not used by a pose update; > 0
    gyro:
      noise_density: 2.4e-4          # rad/s/√Hz (0.014 °/s/√Hz); > 0
      bias_std: 0.0175               # rad/s, prior σ of the bias (±1 °/s); > 0
      bias_walk: 1.0e-5              # rad/s/√s, random walk of the bias; > 0
    accel:
      noise_density: 1.9e-3          # m/s²/√Hz (190 µg/√Hz); > 0
      bias_std: 0.2                  # m/s², prior σ of the bias (±20 mg); > 0
      bias_walk: 1.0e-4              # m/s²/√s, random walk of the bias; > 0

# The load carried by the F/T sensor (paper Eq. 29), in the sensor frame. Default: the paper's
# aluminium cylinder, 1.042 kg, 11.5 cm diameter, 3.6 cm high, its axis along the sensor's z and
# its centre of mass 3.8 cm along z (a 2 cm adapter plus half the height: the offset used by
# tests/contact/free_motion_test.cpp).
load:
  mass: 1.042                 # kg; > 0
  com: [0.0, 0.0, 0.038]      # m, centre of mass, sensor frame
  # kg·m², inertia tensor about the centre of mass, sensor axes; products of inertia are tensor
  # entries (xy = −Σ m·x·y, as in URDF). Give EITHER inertia_com OR inertia_sensor (about the
  # sensor origin), not both; xx, yy, zz required, xy, xz, yz default to 0. Must be physical:
  # positive definite with principal moments I1 + I2 >= I3.
  # Here the solid cylinder: xx = yy = m(3r² + h²)/12, zz = m r²/2 (r = 5.75 cm, h = 3.6 cm).
  inertia_com: {xx: 9.738141e-4, xy: 0.0, xz: 0.0, yy: 9.738141e-4, yz: 0.0, zz: 1.722556e-3}
  # Uncertainty of the parameters Φ = [m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]
  # about the sensor origin (Eq. 31): ΔΦ_j = relative·|Φ_j| + absolute_j.
  uncertainty:
    relative: 0.02            # 1, the paper's 2 % of nominal; >= 0
    # kg, kg·m ×3, kg·m² ×6, in Φ's order; >= 0. For entries whose nominal value is 0.
    absolute: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    # How the load's error enters the threshold: linear (a bias: the magnitudes of the ten
    # entries' parts, the bound for a load off by ΔΦ in every entry whatever the signs, added to
    # the noise's root) or quadrature (Eq. 31: independent random errors, one root with the noise).
    propagation: linear

# The 6-axis F/T sensor. Wrenches are [fx, fy, fz, tx, ty, tz] (N, N·m) at the sensor origin in
# sensor axes.
sensor:
  # What the sensor reports:
  #   sensor_on_load: the wrench the sensor applies to the load (Eq. 28's sign: at rest with the
  #                   z axis up it reads fz = +m·9.81);
  #   load_on_sensor: the wrench the load applies to the sensor (the opposite sign, fz = −m·9.81).
  reading: sensor_on_load
  # N ×3, N·m ×3; |reading_i| >= range_i is saturation. ATI Mini45: ±145, ±145, ±290 N, ±5 N·m.
  range: [145.0, 145.0, 290.0, 5.0, 5.0, 5.0]
  # N ×3, N·m ×3, σ of the reading's noise (quantisation included): a term of the contact
  # threshold (Eq. 31). ATI Mini45: 0.03 N, 8e-4 N·m. >= 0.
  noise_std: [0.03, 0.03, 0.03, 8.0e-4, 8.0e-4, 8.0e-4]

# Contact estimation (paper Sec. IV, Eq. 30–33): the load's non-contact wrench is removed from the
# reading, the rest is filtered and passed through an adaptive dead-zone. The paper's own chain
# and threshold: config/paper.yaml.
contact:
  # The sensor's offset F_o (Eq. 30), in the reading's own sign.
  offset:
    # estimate: mean of (reading − load at rest) over the first `window` s, which must be at
    #           rest without contact (loadcomp replay refuses the log otherwise);
    # tare:     the sensor was zeroed at rest at the first sample's pose without contact;
    # fixed:    `value` below.
    # The same in the real-time pipeline, which can also estimate it again during a pause
    # (Pipeline::request_offset_estimation, with the `window` and `max_*` keys below).
    mode: estimate
    window: 0.5                     # s, length of the rest window; > 0 (mode: estimate)
    # "At rest" during the window (mode: estimate); each > 0. The differentiator's estimates:
    max_speed: 0.01                 # m/s, ‖v‖
    max_acceleration: 0.6           # m/s², ‖a‖ (the paper's filters' noise at rest reaches 0.36 at its pose noise)
    max_angular_speed: 0.03         # rad/s, ‖ω‖
    max_angular_acceleration: 1.0   # rad/s², ‖ω̇‖
    # The residual is the reading minus the load's gravity at the estimated orientation: the
    # sensor's noise and whatever touches or accelerates the load, whatever the load's mass.
    # N ×3, N·m ×3, its standard deviation over the window (the sensor's noise; more is vibration).
    max_residual_std: [0.25, 0.25, 0.25, 0.02, 0.02, 0.02]
    # N ×3, N·m ×3, how far the mean of each fifth of the window may stray from the window's
    # mean: a push that starts, ends or varies inside the window, or a motion, moves it.
    max_residual_drift: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
    # N ×3, N·m ×3, the largest offset the sensor has: a larger estimate (a push held through
    # the window) is refused. Default: 5 % of an ATI Mini45's range; > 0.
    max_offset: [7.0, 7.0, 14.0, 0.25, 0.25, 0.25]
    # true: the sensor may have been zeroed with the load on at an unknown pose, so an offset
    # that is the load's weight at some orientation (plus max_offset) is accepted too. A push
    # of about the load's weight then passes for such a tare.
    tare_under_load: false
    value: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # N ×3, N·m ×3, F_o (mode: fixed only)
  # The stages before the low-pass, against impacts (the paper has none: median_window 0,
  # rate_limit .inf).
  filter:
    # s, running median over this window (the nearest odd number of samples at `rate`): removes
    # pulses shorter than half of it and delays by half of it (0.05: knocks up to 24 ms vanish
    # whole, 24 ms more delay). 0 = off; >= 0.
    median_window: 0.0
    # N/s ×3, N·m/s ×3, fastest change that passes: a push of F in a ramp of T s changes at
    # most at π·F/(2T) (30 N in 0.3 s: 157 N/s, slowed here; F/T up to 64 N/s passes
    # unchanged), a 40 N knock of 15 ms at 8400 N/s. > 0, .inf = off.
    rate_limit: [100.0, 100.0, 100.0, 20.0, 20.0, 20.0]
  # The low-pass, run at `rate`: critically_damped (order equal real poles, no overshoot) or
  # butterworth (the paper's: order 4, cutoff 2.5 Hz, 170 ms of delay).
  low_pass:
    type: critically_damped
    order: 2                        # 1 … 16
    cutoff: 15.0                    # Hz, −3 dB; > 0 and < rate / 2
  # The threshold F_th = scale ⊙ ΔF_nc + F_min (Eq. 31–32); ΔF_nc adds in quadrature the
  # differentiator's σ (× confidence) through the load model, the tilt below, sensor.noise_std
  # and the estimated offset's own error, and to that the load's bias from load.uncertainty.
  # N ×3, N·m ×3: F_min of Eq. 32, the constant margin (the paper's); >= 0.
  f_min: [0.4, 0.4, 0.4, 0.1, 0.1, 0.1]
  # ΔΘ = confidence·σ for every estimate in Eq. 31 (2 → 95 %, the paper's); > 0.
  confidence: 2.0
  # rad, σ of the estimated orientation's error (it tilts gravity in sensor axes); >= 0.
  orientation_std: 1.0e-4
  # true: the load parameters' error counts from the pose where the offset was estimated or
  # tared (it is part of the offset there), plus the estimated offset's own error; false: Eq. 31
  # as the paper has it.
  relative_to_offset: true
  # How the estimates' errors add within their terms of ΔF_nc (the load's:
  # load.uncertainty.propagation): quadrature (Eq. 31, independent errors) or
  # linear (their magnitudes: the bound for errors that move together, as a differentiator's
  # lag does across a, ω and ω̇).
  propagation: quadrature
  # Per component, the factor on ΔF_nc; contact::ThresholdCalibration fits it to a log
  # without contact. > 0.
  scale: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  # true: the dead-zone uses the largest F_th over the filter's memory (the median's window
  # and 99 % of the low-pass's impulse response: 46 ms here), which covers every error the
  # filtered estimate still holds; false: the sample's F_th (the paper's).
  threshold_hold: true

# Admittance controller (paper Sec. II, Eq. 1: Λ_d·V̇ + D_d·V = F_c), in the compliance frame:
# translation of the sensor origin in base axes, rotation about the sensor origin in
# `angular_axes`. Rows/columns and vectors in the order [x y z (linear), x y z (angular)].
admittance:
  # Λ_d: 6 diagonal values (kg ×3, kg·m² ×3), each > 0, or 6 rows of 6 (a full matrix,
  # symmetric positive definite). The default feels like a light object whatever the payload.
  inertia: [10.0, 10.0, 10.0, 0.5, 0.5, 0.5]
  # D_d: the same forms (N·s/m ×3, N·m·s/rad ×3). Λ/D = 0.25 s on every axis.
  damping: [40.0, 40.0, 40.0, 2.0, 2.0, 2.0]
  # Axes of torque, ω and the angular rows: base (τ rotated to base axes) | sensor (body axes).
  angular_axes: base
  # Norm limits on the commanded motion; > 0, .inf disables.
  max_linear_speed: 0.25           # m/s (ISO 10218-1 collaborative reduced speed)
  max_angular_speed: 0.5           # rad/s
  max_linear_acceleration: 1.0     # m/s², also the rate of a fault stop and of wall braking
  max_angular_acceleration: 2.0    # rad/s², also the rate of a fault stop
  # [v_x v_y v_z ω_x ω_y ω_z] in the compliance frame; a false axis never moves.
  axis_enabled: [true, true, true, true, true, true]
  # m, box in base axes the reference position of the sensor origin never leaves; -.inf / .inf
  # leave an axis unbounded (the default). Set it for the cell. min <= max on every axis.
  workspace:
    min: [-.inf, -.inf, -.inf]
    max: [.inf, .inf, .inf]

# The real-time pipeline (differentiator → contact estimator → admittance, with fault handling).
pipeline:
  # s, a pose or F/T reading whose timestamp is older than this at a step is stale (a fault
  # that stops the motion); > 0.
  max_input_age: 0.02
  # s, after a fault: faults clear and the human input zero (inside the dead-zone) this long
  # before motion resumes; >= 0.
  resume_delay: 0.2
  # After a fault latched: automatic (the rule above) | acknowledge (the rule above, counted
  # from an acknowledgement given while no fault remains: Pipeline::acknowledge).
  resume: automatic
  # m and rad: the reference last sent minus the measured sensor pose above these is a tracking
  # fault; > 0, .inf disables. Twice the worst lag expected at the default speed limits: the
  # servo lag 2/λ of a 15 Hz critically damped loop (21 ms) plus ≈ 25 ms of transport delay
  # (RSI, EGM), i.e. 2 · 0.25 m/s · 46 ms and 2 · 0.5 rad/s · 46 ms. Scale with the speeds.
  max_tracking_error_position: 0.025
  max_tracking_error_orientation: 0.05
  # true: an enabling input (three-position enabling switch, a digital input of the robot)
  # must be held for motion; releasing it stops and latches like a fault.
  enabling_input: false

# The logs that replay, identify and identify-servo read: the column names, the units and the
# orientation convention.
log:
  # loadcomp (t px py pz qw qx qy qz; s, m) | kuka (t X Y Z A B C; s, mm, A B C in degrees,
  # R = Rz(A)·Ry(B)·Rx(C)) | abb (t x y z q1 q2 q3 q4; s, mm, q1 = w). The keys below change
  # the format's choice; left out, they keep it:
  format: loadcomp
  # time_unit: s             # of t: s | ms | us | ns
  # position_unit: m         # of the positions (pose and reference): m | mm
  # orientation: quaternion  # quaternion | zyx_deg | zyx_rad (columns a b c, ref_a ref_b ref_c)
  # columns: {t: time, px: X}  # loadcomp's name: the log's header name

# The robot and F/T sensor of a cell (`loadcomp run`) have no default: without a `drivers:`
# section loadcomp talks to no hardware. Keys: docs/configuration.md; example:
# config/cell_kuka_ati.yaml.

# Hand guiding in closed loop (paper Sec. II, V-D): the admittance controller drives a stiff
# position-controlled robot carrying the aluminium cylinder; the operator pushes it in four
# directions, then knocks it twice. Every key is optional (defaults: sim::ClosedLoopParams).
name: hand_guiding
description: closed loop, four pushes in different directions, two 40 N impacts
mode: closed_loop            # closed_loop | open_loop
duration: 16.0               # s
rate: 500                    # Hz, loop rate
substeps: 10                 # plant integration steps per period
seed: 3                      # robot noise = seed, sensor noise = seed + 1, Φ error = seed + 2
start: {position: [0.5, 0.0, 0.4], rotation: [0, 1, 0, 0]}   # sensor frame, [w, x, y, z]: z down
load: {mass: 1.042, com: [0, 0, 0.038], radius: 0.0575, height: 0.036}  # solid cylinder
parameter_error: 0.02        # the controller's Φ: each entry ×(1 ± 0.02), seeded
robot:
  bandwidth: 15              # Hz, critically damped position loop
  position_noise: 1.0e-5     # m
  rotation_noise: 1.0e-5     # rad
  position_resolution: 0     # m, 0 = off
  quaternion_resolution: 0
  quaternion_sign: random    # positive | negative | alternating | random
  flange_to_sensor: {translation: [0, 0, 0.03], rotation: [1, 0, 0, 0]}
sensor:                      # ATI Mini45
  reading: sensor_on_load    # sensor_on_load | load_on_sensor
  noise_std: [0.03, 0.03, 0.03, 8.0e-4, 8.0e-4, 8.0e-4]
  resolution: [0.0625, 0.0625, 0.0625, 0.00132979, 0.00132979, 0.00132979]
  offset: [1.5, -2.0, 3.0, 0.05, -0.03, 0.02]
  offset_drift: [0.002, -0.001, 0.001, 0, 0, 0]      # per s
  range: [145, 145, 290, 5, 5, 5]
mount: {enabled: false, frequency: 20, rotational_frequency: 30, damping_ratio: 0.05}
human:
  pushes:                    # force in base axes at the plateau, point in load axes
    - {start: 1.0, duration: 2.0, ramp: 0.3, force: [12, 0, 0], point: [0, 0.0575, 0.038]}
    - {start: 3.5, duration: 2.0, ramp: 0.3, force: [0, -8, 0], point: [0.0575, 0, 0.038]}
    - {start: 6.0, duration: 1.5, ramp: 0.3, force: [0, 0, 6], point: [0, 0, 0.056]}
    - {start: 8.0, duration: 2.0, ramp: 0.4, force: [-6, 6, 0], point: [0, 0, 0.038]}
  impacts:                   # half-sine pulses
    - {time: 12.0, duration: 0.015, force: [0, 40, 0], point: [0, -0.0575, 0.038]}
    - {time: 14.0, duration: 0.015, force: [-40, 0, 0], point: [0.0575, 0, 0.02]}
imu:                         # an IMU on the sensor (sim::ImuParams, BMI088-class)
  enabled: false
  fuse: false                # the pipeline fuses its samples (differentiator.imu.enabled)
  rate: 1000                 # Hz
  translation: [0, 0, 0]     # m, p_sensor_imu: the lever arm, sensor axes
  rotation: [1, 0, 0, 0]     # q_sensor_imu, [w, x, y, z]
  gyro_noise_density: 2.4e-4      # rad/s/√Hz
  accel_noise_density: 1.9e-3     # m/s²/√Hz
  gyro_bias: [0.005, -0.003, 0.004]   # rad/s, IMU axes
  accel_bias: [0.08, -0.05, 0.10]     # m/s², IMU axes
  gyro_bias_walk: 0          # rad/s/√s
  accel_bias_walk: 0         # m/s²/√s
  seed: 11
faults: []                   # [{kind: pose_missing | pose_stale | reading_missing |
                             #   reading_stale | reading_nan | saturation | robot_held |
                             #   clock_stuck | imu_missing | imu_stale | imu_nan, start, end, force}]
controller:                  # control::AdmittanceControllerParams, diagonal Λ_d and D_d
  inertia: [10, 10, 10, 0.5, 0.5, 0.5]
  damping: [40, 40, 40, 2, 2, 2]
  max_linear_speed: 0.25     # m/s
  max_angular_speed: 0.5     # rad/s
  max_linear_acceleration: 1.0
  max_angular_acceleration: 2.0
  max_input_age: 0.02        # s
